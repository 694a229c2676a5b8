# index: searching the collection in memory. The snapshot of every stored
# model's ranking forms, the HNSW prefilter (hnswlib, header only) and the
# Index that keeps both current with the store and ranks queries. Over
# storage and the plain match library; no geometry, no SQL of its own.
file(GLOB index_sources CONFIGURE_DEPENDS src/*.cpp)
add_library(topomatch_index STATIC ${index_sources})
target_include_directories(topomatch_index PUBLIC include PRIVATE src)
target_link_libraries(topomatch_index PUBLIC topomatch_storage topomatch_match PRIVATE Threads::Threads)
