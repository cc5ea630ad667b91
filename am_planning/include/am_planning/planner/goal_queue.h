// The planning nodelet's hand-over between its callbacks and its one worker thread, ROS-free:
// a bounded FIFO of jobs (goals) that any thread may push to, a "the map changed" flag fed by
// map revisions (it goes before any queued job), and a stop that wakes the worker and hands
// back the jobs left, so every job gets an answer. Thread-safe; header-only (a template on the
// job type). Tested from several threads, also under ThreadSanitizer (make sanitize).
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <utility>
#include <vector>

namespace am_planning {

template <typename Job>
class GoalQueue {
 public:
  enum class Push { kQueued, kFull, kStopping };
  enum class Next { kJob, kMapChanged, kStopped, kTimeout };

  /// At most `capacity` (>= 1) jobs wait at a time.
  explicit GoalQueue(std::size_t capacity) : capacity_(capacity) {
    if (capacity_ < 1) throw std::invalid_argument("GoalQueue: capacity must be >= 1");
  }
  GoalQueue(const GoalQueue&) = delete;
  GoalQueue& operator=(const GoalQueue&) = delete;

  /// Queues the job (kQueued), or leaves it in *job and says why not: the queue is full or
  /// stopping. The caller answers a refused job itself.
  Push push(Job* job) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stopping_) return Push::kStopping;
      if (queue_.size() >= capacity_) return Push::kFull;
      queue_.push_back(std::move(*job));
    }
    cv_.notify_one();
    return Push::kQueued;
  }

  /// The map's current revision (e.g. polled by a timer). The first one seen is the map every
  /// plan was made on; each later change raises the map-changed flag once.
  void mapRevision(uint64_t revision) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (revision == revision_) return;
      const bool first = !has_revision_;
      has_revision_ = true;
      revision_ = revision;
      if (first) return;
      map_changed_ = true;
    }
    cv_.notify_one();
  }

  /// Blocks until there is something to do: kStopped after stop(), else kMapChanged (flag
  /// cleared) before any queued job, else kJob with the oldest job moved into *job.
  Next next(Job* job) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [this] { return ready(); });
    return take(job);
  }

  /// As next(), but kTimeout when nothing came within `timeout_s` seconds (the receding-
  /// horizon loop wakes to replan).
  Next nextWithin(Job* job, double timeout_s) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!cv_.wait_for(lock, std::chrono::duration<double>(timeout_s), [this] { return ready(); }))
      return Next::kTimeout;
    return take(job);
  }

  /// Refuses further pushes and wakes the worker (next() returns kStopped). Idempotent.
  void stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    cv_.notify_all();
  }

  /// The jobs still waiting (oldest first), removed from the queue; after stop() nothing
  /// can be added any more, so these are the last.
  std::vector<Job> takeAll() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<Job> left;
    for (Job& j : queue_) left.push_back(std::move(j));
    queue_.clear();
    return left;
  }

  std::size_t size() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return queue_.size();
  }
  std::size_t capacity() const { return capacity_; }

 private:
  bool ready() const { return stopping_ || !queue_.empty() || map_changed_; }
  Next take(Job* job) {  // under mutex_, ready()
    if (stopping_) return Next::kStopped;
    if (map_changed_) {
      map_changed_ = false;
      return Next::kMapChanged;
    }
    *job = std::move(queue_.front());
    queue_.pop_front();
    return Next::kJob;
  }

  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Job> queue_;
  bool stopping_{false};
  bool has_revision_{false};
  uint64_t revision_{0};
  bool map_changed_{false};
};

}  // namespace am_planning
