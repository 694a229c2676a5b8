// The encoded display meshes most recently answered for stored models
// (GET /models/{id}/mesh), so that a collection of large meshes is read from
// its stored files once rather than once per visitor and preview: reading a
// 50k-vertex OFF is most of a 0.3-0.5 s answer, a cached one is a copy.
// Thread-safe: every member may be called from any thread.
#pragma once

#include <cstddef>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <utility>

namespace topomatch::api {

class DisplayMeshCache {
public:
  /// Holds at most `budget_bytes` of encoded meshes (keys not counted); 0 holds nothing.
  explicit DisplayMeshCache(std::size_t budget_bytes) noexcept : budget_(budget_bytes) {}

  /// The bytes kept under `key`, now the most recent; nullptr when absent.
  /// Keys must name the bytes exactly (the stored mesh's hash and the size
  /// asked for), since nothing here notices a model that changed.
  std::shared_ptr<const std::string> get(const std::string& key);
  /// Keeps `bytes` under `key` as the most recent entry, dropping the least
  /// recent ones until the budget holds; bytes larger than the budget are not kept.
  void put(const std::string& key, std::shared_ptr<const std::string> bytes);

  std::size_t bytes() const;    ///< encoded bytes held
  std::size_t entries() const;  ///< meshes held

private:
  using Entry = std::pair<std::string, std::shared_ptr<const std::string>>;
  const std::size_t budget_;
  mutable std::mutex mutex_;
  std::list<Entry> recent_;  ///< most recent first
  std::unordered_map<std::string, std::list<Entry>::iterator> index_;
  std::size_t bytes_ = 0;
};

}  // namespace topomatch::api
