// A nodelet's OWN callback queue, served by its own single-threaded AsyncSpinner: callbacks
// of handles made by handle() never wait behind the manager's shared queue (a planning
// solve, a slow callback of another nodelet), and one thread means they need no lock.
// ROS side only.
#pragma once

#include <ros/callback_queue.h>
#include <ros/node_handle.h>
#include <ros/spinner.h>

#include <memory>

namespace am_planning::ros_adapter {

class OwnCallbackThread {
 public:
  OwnCallbackThread() = default;
  OwnCallbackThread(const OwnCallbackThread&) = delete;
  OwnCallbackThread& operator=(const OwnCallbackThread&) = delete;
  ~OwnCallbackThread() { stop(); }

  /// A copy of `base` (same namespace) whose subscriptions, timers and services run here.
  ros::NodeHandle handle(const ros::NodeHandle& base) {
    ros::NodeHandle nh(base);
    nh.setCallbackQueue(&queue_);
    return nh;
  }

  /// Starts serving the queue (after the handles' subscriptions and timers are set up).
  void start() {
    spinner_ = std::make_unique<ros::AsyncSpinner>(1, &queue_);
    spinner_->start();
  }

  /// Stops the thread; no callback runs after this returns. Idempotent.
  void stop() {
    if (spinner_) spinner_->stop();
  }

 private:
  ros::CallbackQueue queue_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;
};

}  // namespace am_planning::ros_adapter
