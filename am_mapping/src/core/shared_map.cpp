#include "am_mapping/shared_map.h"

#include <map>
#include <mutex>

namespace am_mapping {

SharedMap::ReadHandle SharedMap::read() const {
  std::shared_lock<std::shared_mutex> lock(mutex_);
  const OccupancyMap* map = map_.get();
  return ReadHandle(std::move(lock), map);
}

void SharedMap::reset(std::unique_ptr<OccupancyMap> map) {
  // Destroy the old map outside the lock: readers are not blocked by the deallocation.
  std::unique_ptr<OccupancyMap> old;
  {
    std::unique_lock<std::shared_mutex> lock(mutex_);
    old = std::move(map_);
    map_ = std::move(map);
  }
}

bool SharedMap::modify(const std::function<void(OccupancyMap&)>& update) {
  std::unique_lock<std::shared_mutex> lock(mutex_);
  if (!map_) return false;
  update(*map_);
  return true;
}

std::shared_ptr<SharedMap> SharedMap::registry(const std::string& name) {
  // Function-local statics: initialised on first use, safe across nodelet libraries
  // loaded into one manager since they all link this one shared library.
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<SharedMap>> maps;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = maps[name];
  if (!slot) slot = std::make_shared<SharedMap>();
  return slot;
}

}  // namespace am_mapping
