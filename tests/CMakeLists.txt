# Catch2 executables that mirror the libraries (tests/<module>/..., one file
# per public header), a support library shared by them, the layering check,
# Google Benchmark executables (tests/bench/*.cpp) and, in a clang fuzz build,
# the libFuzzer targets.

if(TOPOMATCH_FUZZ)
  file(GLOB fuzz_sources CONFIGURE_DEPENDS fuzz/*.cpp)
  foreach(src ${fuzz_sources})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE topomatch_api topomatch_index topomatch_storage topomatch_geometry topomatch_match CGAL::CGAL)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  endforeach()
  return()
endif()

find_package(Catch2 2.13 REQUIRED)
include(Catch)

# Test code is compiled for a quick build rather than for speed (-O1, several
# files per translation unit): what the tests exercise is the libraries,
# which keep the project's flags. Two thirds of a clean build's CPU time went
# to test files before (docs/architecture.md, "Build time").
set(test_compile_options -O1)
add_library(topomatch_test_support STATIC support/catch_main.cpp support/test_support.cpp)
target_compile_options(topomatch_test_support PRIVATE ${test_compile_options})
# Catch2's own runner: compiled once, run briefly; optimizing it buys nothing.
set_source_files_properties(support/catch_main.cpp PROPERTIES COMPILE_OPTIONS -O0)
target_include_directories(topomatch_test_support PUBLIC support)
target_link_libraries(topomatch_test_support PUBLIC topomatch_base Catch2::Catch2)
target_compile_definitions(topomatch_test_support PUBLIC
  TOPOMATCH_SHARED_DATA="${TOPOMATCH_SHARED_DATA}"
  TOPOMATCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  TOPOMATCH_BINARY="$<TARGET_FILE:topomatch>"
  TOPOMATCH_SANITIZED=$<BOOL:${TOPOMATCH_SANITIZE}>)

find_package(SQLite3 REQUIRED)
# Reading a database behind the Store's back (integrity, raw descriptor rows):
# for the tests only.
add_library(topomatch_test_sqlite STATIC support/sqlite_inspect.cpp)
target_compile_options(topomatch_test_sqlite PRIVATE ${test_compile_options})
target_link_libraries(topomatch_test_sqlite PUBLIC topomatch_test_support topomatch_storage PRIVATE SQLite::SQLite3)

# name | source folders | libraries. tests_match links no geometry: it shows
# that matching and ranking build and run without CGAL.
set(suites
  "match|core/base core/match|topomatch_match"
  "core|core/mesh core/shapes core/geodesic core/spectral core/descriptor|topomatch_geometry topomatch_match CGAL::CGAL"
  "eval|eval|topomatch_eval"
  "storage|storage|topomatch_test_sqlite topomatch_storage topomatch_geometry SQLite::SQLite3"
  "index|index|topomatch_test_sqlite topomatch_index topomatch_geometry SQLite::SQLite3"
  "api|api|topomatch_api SQLite::SQLite3"
  "server|server|topomatch_test_sqlite topomatch_api")

# catch_discover_tests splits a name at ';' into a filter that matches no case,
# and a filter that matches nothing passes: such a case would never run.
file(GLOB_RECURSE test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source ${test_sources})
  file(STRINGS ${source} named_with_semicolon REGEX "TEST_CASE\\(\"[^\"]*;")
  if(named_with_semicolon)
    message(FATAL_ERROR "${source}: a TEST_CASE name holds a ';', which ctest cannot run: ${named_with_semicolon}")
  endif()
endforeach()

foreach(suite ${suites})
  string(REPLACE "|" ";" parts "${suite}")
  list(GET parts 0 name)
  list(GET parts 1 folders)
  list(GET parts 2 libraries)
  string(REPLACE " " ";" folders "${folders}")
  string(REPLACE " " ";" libraries "${libraries}")
  set(sources)
  foreach(folder ${folders})
    file(GLOB found CONFIGURE_DEPENDS ${folder}/*.cpp)
    list(APPEND sources ${found})
  endforeach()
  add_executable(tests_${name} ${sources})
  target_compile_options(tests_${name} PRIVATE ${test_compile_options})
  set_target_properties(tests_${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
  target_include_directories(tests_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/core)
  target_link_libraries(tests_${name} PRIVATE topomatch_test_support ${libraries} Threads::Threads)
  target_compile_definitions(tests_${name} PRIVATE CGAL_NO_DEPRECATION_WARNINGS)
  # Catch2 (and, for the geometry, CGAL) parsed once per executable rather than per file.
  if(name STREQUAL "core")
    target_precompile_headers(tests_core PRIVATE <catch2/catch.hpp> ${PROJECT_SOURCE_DIR}/core/geometry/src/cgal_pch.hpp)
  elseif(name MATCHES "^(api|eval|server)$")
    target_precompile_headers(tests_${name} PRIVATE <catch2/catch.hpp> <nlohmann/json.hpp>)
  else()
    target_precompile_headers(tests_${name} PRIVATE <catch2/catch.hpp>)
  endif()
  # A case that lacks what it needs (../shared/data, curl, a web build) says
  # "SKIPPED: why" and returns: ctest reports it skipped, not passed.
  catch_discover_tests(tests_${name} TEST_PREFIX "${name}: " PROPERTIES TIMEOUT 600 SKIP_REGULAR_EXPRESSION "SKIPPED: ")
endforeach()
# Only the server's tests run the built executable.
add_dependencies(tests_server topomatch)

# The layering rule of docs/architecture.md, checked on every source file.
add_test(NAME "layering: no include crosses a forbidden arrow"
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layers.py ${PROJECT_SOURCE_DIR})
add_test(NAME "layering: the check catches each kind of violation"
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layers.py --self-test)

# The web page in headless Chromium against a real `topomatch serve`
# (tests/web/page_test.mjs); it skips (77) without Chromium or puppeteer-core,
# and writes its screenshots to build/screenshots/.
find_program(NODE_EXECUTABLE node)
if(NODE_EXECUTABLE)
  add_test(NAME "web: the page in headless Chromium"
           COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/web/page_test.mjs $<TARGET_FILE:topomatch>
                   ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/screenshots)
else()
  add_test(NAME "web: the page in headless Chromium"
           COMMAND sh -c "echo 'SKIP: node is not installed (make setup needs Node.js 20 with npm)'; exit 77")
endif()
set_tests_properties("web: the page in headless Chromium" PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180)

# Benchmarks are built by `make bench`, not by the default target.
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS bench/*.cpp)
add_custom_target(benchmarks)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} EXCLUDE_FROM_ALL ${src})
  add_dependencies(benchmarks ${name})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(${name} PRIVATE topomatch_api topomatch_index topomatch_storage topomatch_geometry topomatch_match
                        CGAL::CGAL benchmark::benchmark Threads::Threads)
  target_compile_definitions(${name} PRIVATE CGAL_NO_DEPRECATION_WARNINGS TOPOMATCH_SHARED_DATA="${TOPOMATCH_SHARED_DATA}"
                                            TOPOMATCH_BINARY="$<TARGET_FILE:topomatch>")
endforeach()
add_dependencies(bench_server topomatch)

# The slow cases of the attack on the server (tests/attack/attacks.py), each a
# few seconds under a short timeout; full-disk skips unless run as root.
foreach(case fd-exhaustion connection-cap big-upload fans full-disk)
  add_test(NAME "attack: ${case}" COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/attack/attacks.py $<TARGET_FILE:topomatch> ${case})
  set_tests_properties("attack: ${case}" PROPERTIES TIMEOUT 60 SKIP_RETURN_CODE 77)
endforeach()

# docs/api.md's examples are real answers: each request sent to a real server,
# each answer's keys and status compared with what is written
# (tests/server/api_examples.py; --write regenerates them).
add_test(NAME "docs: api.md's examples are the server's answers"
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/server/api_examples.py $<TARGET_FILE:topomatch>
                 ${PROJECT_SOURCE_DIR}/docs/api.md)
set_tests_properties("docs: api.md's examples are the server's answers" PROPERTIES TIMEOUT 120)
