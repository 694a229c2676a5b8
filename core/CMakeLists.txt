# core: geometry only. No HTTP, SQL or JSON; CGAL stays PRIVATE so that only
# the few .cpp files here instantiate its templates.
file(GLOB core_sources CONFIGURE_DEPENDS src/*.cpp)
add_library(topomatch_core STATIC ${core_sources})
target_include_directories(topomatch_core PUBLIC include PRIVATE src)
target_link_libraries(topomatch_core PRIVATE CGAL::CGAL Threads::Threads)
target_compile_definitions(topomatch_core PRIVATE CGAL_NO_DEPRECATION_WARNINGS)
target_precompile_headers(topomatch_core PRIVATE src/cgal_pch.hpp)
