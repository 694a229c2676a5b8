# core: geometry only. No HTTP, SQL or JSON; CGAL stays PRIVATE so that only
# the few .cpp files here instantiate its templates.
file(GLOB core_sources CONFIGURE_DEPENDS src/*.cpp)
add_library(topomatch_core STATIC ${core_sources})
target_include_directories(topomatch_core PUBLIC include PRIVATE src)
target_link_libraries(topomatch_core PRIVATE CGAL::CGAL Threads::Threads)
target_compile_definitions(topomatch_core PRIVATE CGAL_NO_DEPRECATION_WARNINGS)
target_precompile_headers(topomatch_core PRIVATE src/cgal_pch.hpp)
# Eigen (header-only) for the heat method's sparse Cholesky, in that one file:
# on the whole target CGAL's config.h would switch Eigen code paths on in every
# other file too, and the precompiled header would no longer match them.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
set_source_files_properties(src/heat_distance.cpp PROPERTIES
  INCLUDE_DIRECTORIES "${EIGEN3_INCLUDE_DIR}"
  COMPILE_DEFINITIONS CGAL_EIGEN3_ENABLED
  SKIP_PRECOMPILE_HEADERS ON)
if(TOPOMATCH_SANITIZE)
  # CGAL 5.5.1's Eigen_sparse_matrix() leaves m_is_symmetric unset and swap()
  # reads it (the value is then overwritten): a harmless invalid-bool load in
  # CGAL's code, which -fno-sanitize-recover would turn into an abort.
  set_property(SOURCE src/heat_distance.cpp APPEND PROPERTY COMPILE_OPTIONS -fno-sanitize=bool)
endif()
