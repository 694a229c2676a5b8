# api: maps JSON and HTTP-shaped requests to core and storage. No sockets:
# everything here is callable from a test without a network.
find_package(nlohmann_json 3.10 REQUIRED)
file(GLOB api_sources CONFIGURE_DEPENDS src/*.cpp)
add_library(topomatch_api STATIC ${api_sources})
target_include_directories(topomatch_api PUBLIC include PRIVATE src)
target_link_libraries(topomatch_api PUBLIC topomatch_geometry topomatch_index topomatch_storage
                                           nlohmann_json::nlohmann_json PRIVATE Threads::Threads)
# nlohmann-json is most of each file's compile time: parsed once per target.
target_precompile_headers(topomatch_api PRIVATE <nlohmann/json.hpp>)
