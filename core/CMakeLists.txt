# core: geometry and matching, no HTTP, SQL or JSON. Four targets, each with
# its own include root, so that a room that may not use another cannot even
# find its headers (docs/architecture.md):
#   topomatch_base      errors, hashing, files, threads           base/
#   topomatch_model     the value types every layer passes around model/  (header only)
#   topomatch_match     comparing and ranking descriptors         match/
#   topomatch_geometry  mesh input, shapes, geodesics, spectra,   geometry/
#                       descriptors (CGAL, Eigen, Spectra and meshoptimizer, all PRIVATE)
# tests/layering checks what CMake cannot (which headers may reach CGAL).

add_library(topomatch_base STATIC base/src/cpu_budget.cpp base/src/error.cpp base/src/read_file.cpp base/src/sha256.cpp
            base/src/worker_pool.cpp base/src/write_file.cpp)
target_include_directories(topomatch_base PUBLIC base/include)
target_link_libraries(topomatch_base PUBLIC Threads::Threads)

add_library(topomatch_model INTERFACE)
target_include_directories(topomatch_model INTERFACE model/include)
target_link_libraries(topomatch_model INTERFACE topomatch_base)

file(GLOB match_sources CONFIGURE_DEPENDS match/src/*.cpp)
add_library(topomatch_match STATIC ${match_sources})
target_include_directories(topomatch_match PUBLIC match/include PRIVATE match/src)
target_link_libraries(topomatch_match PUBLIC topomatch_model)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(meshoptimizer REQUIRED)
set(geometry_rooms mesh shapes geodesic spectral descriptor)
set(geometry_sources)
set(geometry_private)
foreach(room ${geometry_rooms})
  file(GLOB found CONFIGURE_DEPENDS geometry/src/${room}/*.cpp)
  list(APPEND geometry_sources ${found})
  list(APPEND geometry_private geometry/src/${room})
endforeach()
add_library(topomatch_geometry STATIC ${geometry_sources})
target_include_directories(topomatch_geometry PUBLIC geometry/include PRIVATE ${geometry_private})
# Spectra (libspectra-dev) is header-only under /usr/include/Spectra, on Eigen.
target_link_libraries(topomatch_geometry PUBLIC topomatch_model PRIVATE CGAL::CGAL Eigen3::Eigen
                      meshoptimizer::meshoptimizer)
target_compile_definitions(topomatch_geometry PRIVATE CGAL_NO_DEPRECATION_WARNINGS)
# Parsing CGAL's headers once instead of per file is most of core's build
# time; the precompiled header goes only to the files that include CGAL
# (directly or through mesh.hpp, read_mesh.hpp, generate_shape.hpp): loading
# it costs a plain file more than that file's own compilation.
target_precompile_headers(topomatch_geometry PRIVATE geometry/src/cgal_pch.hpp)
foreach(src ${geometry_sources})
  file(STRINGS ${src} cgal_includes
       REGEX "#include (<CGAL/|\"topomatch/(mesh/mesh|mesh/read_mesh|shapes/generate_shape)\\.hpp\"|\"mesh_measure\\.hpp\")")
  if(NOT cgal_includes)
    set_source_files_properties(${src} PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
  endif()
endforeach()
