// Live tuning of the planning nodelet (issue 21): a dynamic_reconfigure server (cfg/
// PlanningTuning.cfg) started from the validated YAML configuration, and the bridge's live
// envelope (~envelope of the bridge, am_msgs/Envelope). A change is judged here (the
// planner's and the receding horizon's own validation) and taken by the worker before its next
// plan: never applied to a trajectory being flown. A refused change keeps the previous values,
// logged and published on ~tuning_status (am_msgs/TuningStatus).
#pragma once

#include <am_msgs/Envelope.h>
#include <am_msgs/TuningStatus.h>
#include <am_planning/PlanningTuningConfig.h>
#include <dynamic_reconfigure/server.h>
#include <ros/ros.h>

#include <memory>
#include <mutex>
#include <string>

#include "am_planning/nodelets/planning/planning_config.h"
#include "am_planning/planner/live_tuning.h"

namespace am_planning::ros_adapter {

/// What the worker applies before its next plan.
struct TunedSettings {
  PlannerConfig planner;            ///< tuned, its limits within the bridge's live envelope
  double replan_lead_time{0.4};     ///< s
  RecedingHorizonConfig horizon;    ///< for the next online goal
};

class PlanningTuner {
 public:
  /// Serves dynamic_reconfigure at `pnh`; subscribes to `envelope_topic` (empty: none).
  PlanningTuner(ros::NodeHandle& nh, ros::NodeHandle& pnh, const PlanningConfig& loaded, const std::string& envelope_topic,
                const std::string& owner);
  /// True (and *out) when the settings changed since the last call. Any thread.
  bool take(TunedSettings* out);

 private:
  void onReconfigure(PlanningTuningConfig& c);
  void onEnvelope(const am_msgs::Envelope::ConstPtr& msg);
  /// The settings of `c` on the envelope `envelope`; *why empty when valid.
  TunedSettings settingsOf(const PlanningTuningConfig& c, const DynamicLimits& envelope, std::string* why) const;
  static PlanningTuningConfig toReconfigure(const TunedSettings& s);
  void publish(bool accepted, const std::string& reason);

  const PlanningConfig loaded_;
  const std::string owner_;
  ros::Publisher status_pub_;
  ros::Subscriber envelope_sub_;
  boost::recursive_mutex server_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<PlanningTuningConfig>> server_;

  std::mutex mutex_;  ///< guards the members below (server and envelope callbacks vs the worker)
  TunedSettings current_;
  PlanningTuningConfig current_values_;
  DynamicLimits envelope_;  ///< the bridge's live envelope (the planner's own limits until one arrives)
  bool changed_{false};
};

}  // namespace am_planning::ros_adapter
