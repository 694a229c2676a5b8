# storage: SQLite and core's value types, nothing else (no geometry: it links
# the plain match library for the Signature it keeps per model).
find_package(SQLite3 REQUIRED)
file(GLOB storage_sources CONFIGURE_DEPENDS src/*.cpp)
add_library(topomatch_storage STATIC ${storage_sources})
target_include_directories(topomatch_storage PUBLIC include PRIVATE src)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
target_link_libraries(topomatch_storage PUBLIC topomatch_match PRIVATE SQLite::SQLite3 PkgConfig::ZSTD Threads::Threads)
