// Thread-safe, in-process access to one OccupancyMap, shared between nodelets of one
// manager without copying the map per request. ROS-free (std + OccupancyMap only).
#pragma once

#include <functional>
#include <memory>
#include <shared_mutex>
#include <string>

#include "am_mapping/occupancy_map.h"

namespace am_mapping {

class SharedMap {
 public:
  /// A read view: holds a shared lock for as long as it lives; many readers at once.
  class ReadHandle {
   public:
    const OccupancyMap* operator->() const { return map_; }
    const OccupancyMap& operator*() const { return *map_; }
    explicit operator bool() const { return map_ != nullptr; }

   private:
    friend class SharedMap;
    ReadHandle(std::shared_lock<std::shared_mutex> lock, const OccupancyMap* map)
        : lock_(std::move(lock)), map_(map) {}
    std::shared_lock<std::shared_mutex> lock_;
    const OccupancyMap* map_;
  };

  ReadHandle read() const;
  /// Replaces the whole map (e.g. after loading a file); takes the exclusive lock.
  void reset(std::unique_ptr<OccupancyMap> map);
  /// Runs `update` on the map under the exclusive lock (cloud insertion, clear).
  /// Returns false when there is no map yet.
  bool modify(const std::function<void(OccupancyMap&)>& update);

  /// The process-wide map registered under `name` (created empty on first use): the
  /// mapping nodelet writes it, the planning nodelet in the same manager reads it.
  static std::shared_ptr<SharedMap> registry(const std::string& name);

 private:
  mutable std::shared_mutex mutex_;
  std::unique_ptr<OccupancyMap> map_;
};

}  // namespace am_mapping
