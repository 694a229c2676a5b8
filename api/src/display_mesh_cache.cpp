#include "topomatch/api/display_mesh_cache.hpp"

namespace topomatch::api {

std::shared_ptr<const std::string> DisplayMeshCache::get(const std::string& key) {
  std::lock_guard lock(mutex_);
  auto found = index_.find(key);
  if (found == index_.end()) return nullptr;
  recent_.splice(recent_.begin(), recent_, found->second);
  return found->second->second;
}

void DisplayMeshCache::put(const std::string& key, std::shared_ptr<const std::string> bytes) {
  if (!bytes || bytes->size() > budget_) return;
  std::lock_guard lock(mutex_);
  if (auto found = index_.find(key); found != index_.end()) {
    bytes_ -= found->second->second->size();
    recent_.erase(found->second);
    index_.erase(found);
  }
  bytes_ += bytes->size();
  recent_.emplace_front(key, std::move(bytes));
  index_[key] = recent_.begin();
  while (bytes_ > budget_) {
    bytes_ -= recent_.back().second->size();
    index_.erase(recent_.back().first);
    recent_.pop_back();
  }
}

std::size_t DisplayMeshCache::bytes() const {
  std::lock_guard lock(mutex_);
  return bytes_;
}

std::size_t DisplayMeshCache::entries() const {
  std::lock_guard lock(mutex_);
  return recent_.size();
}

}  // namespace topomatch::api
