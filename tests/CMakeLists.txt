# One Catch2 executable per module (tests/<module>/*.cpp, one file per public
# header), a support library shared by them, Google Benchmark executables
# (tests/bench/*.cpp) and, in a clang fuzz build, the libFuzzer targets.

if(TOPOMATCH_FUZZ)
  file(GLOB fuzz_sources CONFIGURE_DEPENDS fuzz/*.cpp)
  foreach(src ${fuzz_sources})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE topomatch_api topomatch_storage topomatch_core CGAL::CGAL)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  endforeach()
  return()
endif()

find_package(Catch2 2.13 REQUIRED)
include(Catch)

file(GLOB support_sources CONFIGURE_DEPENDS support/*.cpp)
add_library(topomatch_test_support STATIC ${support_sources})
target_include_directories(topomatch_test_support PUBLIC support)
target_link_libraries(topomatch_test_support PUBLIC topomatch_core Catch2::Catch2 PRIVATE CGAL::CGAL)
target_compile_definitions(topomatch_test_support PUBLIC
  TOPOMATCH_SHARED_DATA="${TOPOMATCH_SHARED_DATA}"
  TOPOMATCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  TOPOMATCH_BINARY="$<TARGET_FILE:topomatch>"
  TOPOMATCH_SANITIZED=$<BOOL:${TOPOMATCH_SANITIZE}>)

set(module_libs_core    topomatch_core CGAL::CGAL)
find_package(SQLite3 REQUIRED)
set(module_libs_storage topomatch_storage topomatch_core SQLite::SQLite3)
set(module_libs_api     topomatch_api topomatch_storage topomatch_core)
set(module_libs_server  topomatch_api topomatch_storage topomatch_core)

foreach(module core storage api server)
  file(GLOB module_sources CONFIGURE_DEPENDS ${module}/*.cpp)
  if(NOT module_sources)
    continue()
  endif()
  add_executable(tests_${module} ${module_sources})
  target_link_libraries(tests_${module} PRIVATE topomatch_test_support ${module_libs_${module}} Threads::Threads)
  target_compile_definitions(tests_${module} PRIVATE CGAL_NO_DEPRECATION_WARNINGS)
  add_dependencies(tests_${module} topomatch)
  catch_discover_tests(tests_${module} TEST_PREFIX "${module}: " PROPERTIES TIMEOUT 600)
endforeach()

find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS bench/*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE topomatch_test_support topomatch_api topomatch_storage topomatch_core
                        CGAL::CGAL benchmark::benchmark Threads::Threads)
endforeach()
