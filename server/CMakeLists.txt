# server: the `topomatch` executable. Wires Beast, threads and the command line.
find_package(Boost 1.74 REQUIRED COMPONENTS system)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
file(GLOB server_sources CONFIGURE_DEPENDS src/*.cpp)
add_executable(topomatch ${server_sources})
target_include_directories(topomatch PRIVATE src)
target_link_libraries(topomatch PRIVATE topomatch_api topomatch_storage topomatch_core
                      Boost::system CLI11::CLI11 spdlog::spdlog Threads::Threads)
