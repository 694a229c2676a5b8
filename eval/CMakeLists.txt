# eval: retrieval quality on a labelled collection (metrics, labels, the
# paper's variants, the extraction cache, JSON/CSV/SVG reports). A product
# feature: `topomatch eval` runs it on a user's own collection.
find_package(nlohmann_json 3.10 REQUIRED)
file(GLOB eval_sources CONFIGURE_DEPENDS src/*.cpp)
add_library(topomatch_eval STATIC ${eval_sources})
target_include_directories(topomatch_eval PUBLIC include PRIVATE src)
target_link_libraries(topomatch_eval PUBLIC topomatch_geometry topomatch_index topomatch_storage nlohmann_json::nlohmann_json
                                     PRIVATE Threads::Threads)
target_precompile_headers(topomatch_eval PRIVATE <nlohmann/json.hpp>)
