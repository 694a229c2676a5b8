# core: geometry and matching, no HTTP, SQL or JSON. Three targets, so that
# what needs no geometry never compiles or links CGAL:
#   topomatch_base      errors, hashing, files, threads        (plain C++)
#   topomatch_match     comparing and ranking descriptors      (plain C++)
#   topomatch_geometry  mesh input, shapes, geodesics, spectra, descriptors
#                       (CGAL, Eigen and Spectra, all PRIVATE)
# docs/architecture.md says which headers are plain; tests/layering checks it.

add_library(topomatch_base STATIC src/base/cpu_budget.cpp src/base/error.cpp src/base/read_file.cpp src/base/sha256.cpp src/base/write_file.cpp)
target_include_directories(topomatch_base PUBLIC include)
target_link_libraries(topomatch_base PUBLIC Threads::Threads)

file(GLOB match_sources CONFIGURE_DEPENDS src/match/*.cpp)
add_library(topomatch_match STATIC ${match_sources})
target_include_directories(topomatch_match PRIVATE src/match)
target_link_libraries(topomatch_match PUBLIC topomatch_base)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(meshoptimizer REQUIRED)
file(GLOB geometry_sources CONFIGURE_DEPENDS src/mesh/*.cpp src/shapes/*.cpp src/geodesic/*.cpp src/spectral/*.cpp
     src/descriptor/*.cpp)
add_library(topomatch_geometry STATIC ${geometry_sources})
target_include_directories(topomatch_geometry PRIVATE src/mesh src/shapes src/geodesic src/spectral src/descriptor)
# Spectra (libspectra-dev) is header-only under /usr/include/Spectra, on Eigen.
target_link_libraries(topomatch_geometry PUBLIC topomatch_base PRIVATE CGAL::CGAL Eigen3::Eigen
                      meshoptimizer::meshoptimizer)
target_compile_definitions(topomatch_geometry PRIVATE CGAL_NO_DEPRECATION_WARNINGS)
# Parsing CGAL's headers once instead of per file is most of core's build
# time; the precompiled header goes only to the files that include CGAL
# (directly or through mesh.hpp, read_mesh.hpp, generate_shape.hpp): loading
# it costs a plain file more than that file's own compilation.
target_precompile_headers(topomatch_geometry PRIVATE src/cgal_pch.hpp)
foreach(src ${geometry_sources})
  file(STRINGS ${src} cgal_includes
       REGEX "#include (<CGAL/|\"topomatch/(mesh/mesh|mesh/read_mesh|shapes/generate_shape)\\.hpp\"|\"mesh_measure\\.hpp\")")
  if(NOT cgal_includes)
    set_source_files_properties(${src} PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
  endif()
endforeach()
