#include "am_planning/nodelets/planning/planning_tuning.h"

#include <sstream>

#include "am_planning/ros/tuning_messages.h"
#include "am_planning/safety/live_envelope.h"

namespace am_planning::ros_adapter {

PlanningTuner::PlanningTuner(ros::NodeHandle& nh, ros::NodeHandle& pnh, const PlanningConfig& loaded,
                             const std::string& envelope_topic, const std::string& owner)
    : loaded_(loaded), owner_(owner), envelope_(loaded.planner.limits) {
  current_.planner = loaded.planner;
  current_.replan_lead_time = loaded.replan_lead_time;
  current_.horizon = loaded.online.horizon;
  current_values_ = toReconfigure(current_);
  status_pub_ = pnh.advertise<am_msgs::TuningStatus>("tuning_status", 1, true);
  server_ = std::make_unique<dynamic_reconfigure::Server<PlanningTuningConfig>>(server_mutex_, pnh);
  server_->updateConfig(current_values_);  // from the validated YAML, never the .cfg defaults
  server_->setCallback([this](PlanningTuningConfig& c, uint32_t) { onReconfigure(c); });
  if (!envelope_topic.empty()) envelope_sub_ = nh.subscribe(envelope_topic, 2, &PlanningTuner::onEnvelope, this);
}

bool PlanningTuner::take(TunedSettings* out) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!changed_) return false;
  *out = current_;
  changed_ = false;
  return true;
}

PlanningTuningConfig PlanningTuner::toReconfigure(const TunedSettings& s) {
  PlanningTuningConfig c;
  const PlannerTuning t = tuningOf(s.planner);
  c.weight_jerk = t.weight_jerk;
  c.weight_yaw_rate = t.weight_yaw_rate;
  c.weight_joint_rate = t.weight_joint_rate;
  c.weight_time = t.weight_time;
  c.safety_margin = t.safety_margin_m;
  c.audit_separation = t.audit_separation_m;
  c.max_solve_time = t.max_solve_time_s;
  c.replan_lead_time = s.replan_lead_time;
  c.online_replan_period = s.horizon.replan_period_s;
  c.online_lead_time = s.horizon.lead_time_s;
  c.online_max_solve_time = s.horizon.max_solve_time_s;
  c.online_commit_margin = s.horizon.commit.margin_m;
  return c;
}

TunedSettings PlanningTuner::settingsOf(const PlanningTuningConfig& c, const DynamicLimits& envelope,
                                        std::string* why) const {
  PlannerTuning t;
  t.weight_jerk = c.weight_jerk;
  t.weight_yaw_rate = c.weight_yaw_rate;
  t.weight_joint_rate = c.weight_joint_rate;
  t.weight_time = c.weight_time;
  t.safety_margin_m = c.safety_margin;
  t.audit_separation_m = c.audit_separation;
  t.max_solve_time_s = c.max_solve_time;
  TunedSettings s;
  std::string planner_why;
  s.planner = tunedConfig(loaded_.planner, t, envelope, &planner_why);
  s.replan_lead_time = c.replan_lead_time;
  s.horizon = loaded_.online.horizon;
  s.horizon.replan_period_s = c.online_replan_period;
  s.horizon.lead_time_s = c.online_lead_time;
  s.horizon.max_solve_time_s = c.online_max_solve_time;
  s.horizon.commit.margin_m = c.online_commit_margin;
  *why = planner_why;
  if (!(s.replan_lead_time > 0.0)) *why += "replan_lead_time must be > 0; ";
  if (loaded_.online.enabled) *why += s.horizon.validate();
  return s;
}

void PlanningTuner::onReconfigure(PlanningTuningConfig& c) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string why;
  const TunedSettings s = settingsOf(c, envelope_, &why);
  if (!why.empty()) {
    c = current_values_;  // the server reports (and keeps) the previous values
    ROS_WARN_STREAM(owner_ << ": live parameter change refused: " << why);
    return publish(false, why);
  }
  current_ = s;
  current_values_ = c;
  changed_ = true;
  std::ostringstream text;
  text << "from the next plan: weights jerk " << c.weight_jerk << ", yaw_rate " << c.weight_yaw_rate << ", joint_rate "
       << c.weight_joint_rate << ", time " << c.weight_time << "; safety_margin " << c.safety_margin
       << " m, audit_separation " << c.audit_separation << " m; max_solve_time " << c.max_solve_time
       << " s, replan_lead_time " << c.replan_lead_time << " s";
  if (loaded_.online.enabled)
    text << "; online (from the next goal) replan_period " << c.online_replan_period << " s, lead_time "
         << c.online_lead_time << " s, max_solve_time " << c.online_max_solve_time << " s, commit_margin "
         << c.online_commit_margin << " m";
  ROS_INFO_STREAM(owner_ << ": " << text.str());
  publish(true, text.str());
}

void PlanningTuner::onEnvelope(const am_msgs::Envelope::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  DynamicLimits live;
  std::string why;
  if (!ros_conv::envelopeFromMsg(*msg, loaded_.planner.limits, &live, &why)) {
    ROS_WARN_STREAM(owner_ << ": bridge envelope ignored: " << why);
    return publish(false, "bridge envelope ignored: " + why);
  }
  std::string tuned_why;
  const TunedSettings s = settingsOf(current_values_, live, &tuned_why);
  if (!tuned_why.empty()) return publish(false, "bridge envelope ignored: " + tuned_why);
  envelope_ = live;
  current_ = s;
  changed_ = true;
  const std::string text = "planning within " + ros_conv::limitsText(s.planner.limits) + " (the tighter of " +
                           "planning.yaml's limits and the bridge's live envelope) from the next plan";
  ROS_INFO_STREAM(owner_ << ": " << text);
  publish(true, text);
}

void PlanningTuner::publish(bool accepted, const std::string& reason) {
  status_pub_.publish(ros_conv::tuningStatus(accepted, reason, ros::Time::now()));
}

}  // namespace am_planning::ros_adapter
