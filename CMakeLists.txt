cmake_minimum_required(VERSION 3.25)
project(topomatch VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 23)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O2 rather than CMake's -O3 for Release: the same speed on this code
# (docs/architecture.md, "Build time") for about a sixth less compile time.
# A value the user set is kept.
if(CMAKE_CXX_FLAGS_RELEASE STREQUAL "-O3 -DNDEBUG")
  set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "Flags of Release builds" FORCE)
endif()

option(TOPOMATCH_BUILD_TESTS "Build the Catch2 tests and benchmarks" ON)
option(TOPOMATCH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TOPOMATCH_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
if(TOPOMATCH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(TOPOMATCH_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Where the licensed evaluation meshes live; read at run time, never copied.
set(TOPOMATCH_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Folder of ../shared/data")

find_package(Threads REQUIRED)
find_package(CGAL 5.5 REQUIRED)

add_subdirectory(core)
# The fuzz build needs storage (blob decoders), index and api (request parsing) but
# not the server, whose HTTP framing is Beast's: fuzz_request takes over at the
# api::Request the server builds from it.
add_subdirectory(storage)
add_subdirectory(index)
add_subdirectory(api)
if(NOT TOPOMATCH_FUZZ)
  add_subdirectory(eval)
  add_subdirectory(web)
  add_subdirectory(server)
endif()
if(TOPOMATCH_BUILD_TESTS OR TOPOMATCH_FUZZ)
  enable_testing()
  add_subdirectory(tests)
endif()
