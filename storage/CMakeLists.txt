# storage: SQLite persistence of models and their descriptors (Store, the
# blob codecs, the schema and its migrations). It sees core's value types and
# the plain match library (the ranking forms it keeps per model), never the
# geometry: its include path does not have it.
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
file(GLOB storage_sources CONFIGURE_DEPENDS src/*.cpp)
add_library(topomatch_storage STATIC ${storage_sources})
target_include_directories(topomatch_storage PUBLIC include PRIVATE src)
target_link_libraries(topomatch_storage PUBLIC topomatch_match PRIVATE SQLite::SQLite3 PkgConfig::ZSTD Threads::Threads)
