# server: the `topomatch` executable. app/ is the command line (the one file
# that knows CLI11) and main; commands/ one plain function per subcommand;
# http/ the Beast server, its worker pool and settings. The web page's files
# come from web/ (topomatch_web, generated at build time).
find_package(Boost 1.74 REQUIRED COMPONENTS system)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
file(GLOB server_sources CONFIGURE_DEPENDS src/app/*.cpp src/commands/*.cpp src/http/*.cpp)
add_executable(topomatch ${server_sources})
target_include_directories(topomatch PRIVATE src)
target_link_libraries(topomatch PRIVATE topomatch_web topomatch_api topomatch_eval topomatch_index topomatch_storage topomatch_geometry
                      topomatch_match Boost::system CLI11::CLI11 spdlog::spdlog Threads::Threads)
target_precompile_headers(topomatch PRIVATE <nlohmann/json.hpp>)
