// Goal marker nodelet: a 6-DoF interactive marker for the end-effector goal in RViz.
// Drag the arrows to move it, the rings to rotate it; its x axis (the arrow) is the approach
// direction. The menu plans "position + direction" or "position only"; a click on the arrow
// plans with the last chosen mode. Publishes ~ee_goal_full (am_msgs/EeGoal), listens to
// ~result (am_msgs/PlanResult): grey = idle / planning, green = planned, red = failed, and a
// text above the marker gives the reason. Interactive marker topics: <node name>/update etc.
#include <am_msgs/EeGoal.h>
#include <am_msgs/PlanResult.h>
#include <interactive_markers/interactive_marker_server.h>
#include <interactive_markers/menu_handler.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>

#include <Eigen/Geometry>
#include <memory>
#include <mutex>

#include "am_mapping/ros/param_loader.h"
#include "am_planning/nodelets/goal_marker/goal_text.h"

namespace am_planning {

class GoalMarkerNodelet : public nodelet::Nodelet {
 public:
  ~GoalMarkerNodelet() override {
    timer_.stop();
    server_.reset();
  }

 private:
  enum class Outcome { kIdle, kPlanning, kPlanned, kFailed };
  static constexpr const char* kName = "ee_goal";

  void onInit() override {
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    am_mapping::ros_util::ParamLoader p(pnh, getName());
    p.required("frame_id", frame_id_);
    p.optional("scale", scale_);
    p.optional("envelope", envelope_name_);
    // The start pose: the scenario's goal when a scenario is loaded under ~scenario, else ~initial_*.
    p.vector3("initial_position", position_, false);
    p.vector3("initial_direction", direction_, false);
    p.vector3("scenario/goal/ee_position", position_, false);
    p.vector3("scenario/goal/ee_direction", direction_, false);
    if (!(scale_ > 0.0)) p.reject(pnh.resolveName("scale") + " must be > 0");
    if (envelope_name_ != "polyhedron" && envelope_name_ != "sphere")
      p.reject(pnh.resolveName("envelope") + " must be 'polyhedron' or 'sphere' (got '" + envelope_name_ + "')");
    if (!direction_.allFinite() || direction_.norm() < 1e-6)
      p.reject(pnh.resolveName("initial_direction") + " must be a non-zero direction");
    p.finish();
    direction_.normalize();

    goal_pub_ = pnh.advertise<am_msgs::EeGoal>("ee_goal_full", 5);
    result_sub_ = pnh.subscribe("result", 5, &GoalMarkerNodelet::onResult, this);

    server_ = std::make_unique<interactive_markers::InteractiveMarkerServer>(getName(), "", true);
    menu_.insert("Plan (position + direction)",
                 [this](const auto& fb) { plan(fb->pose, am_msgs::EeGoal::DIRECTION_FIXED); });
    menu_.insert("Plan (position only)", [this](const auto& fb) { plan(fb->pose, am_msgs::EeGoal::DIRECTION_NONE); });
    pose_ = poseOf(position_, direction_);
    redraw();
    timer_ = pnh.createTimer(ros::Duration(0.1), &GoalMarkerNodelet::onTimer, this);
  }

  static geometry_msgs::Pose poseOf(const Eigen::Vector3d& p, const Eigen::Vector3d& dir) {
    const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), dir);
    geometry_msgs::Pose pose;
    pose.position.x = p.x();
    pose.position.y = p.y();
    pose.position.z = p.z();
    pose.orientation.w = q.w();
    pose.orientation.x = q.x();
    pose.orientation.y = q.y();
    pose.orientation.z = q.z();
    return pose;
  }

  // ---- callbacks: store, publish the goal ----
  void onFeedback(const visualization_msgs::InteractiveMarkerFeedbackConstPtr& fb) {
    if (fb->event_type == visualization_msgs::InteractiveMarkerFeedback::BUTTON_CLICK) {
      plan(fb->pose, last_mode_);
    } else if (fb->event_type == visualization_msgs::InteractiveMarkerFeedback::POSE_UPDATE) {
      std::lock_guard<std::mutex> lock(mutex_);
      pose_ = fb->pose;
    }
  }

  void plan(const geometry_msgs::Pose& pose, uint8_t mode) {
    am_msgs::EeGoal goal;
    goal.header.frame_id = frame_id_;
    goal.header.stamp = ros::Time::now();
    goal.position = pose.position;
    const auto& o = pose.orientation;
    const Eigen::Vector3d x = Eigen::Quaterniond(o.w, o.x, o.y, o.z).normalized().toRotationMatrix().col(0);
    goal.direction.x = x.x();
    goal.direction.y = x.y();
    goal.direction.z = x.z();
    goal.direction_mode = mode;
    goal.envelope = envelope_name_ == "sphere" ? am_msgs::EeGoal::ENVELOPE_SPHERE : am_msgs::EeGoal::ENVELOPE_POLYHEDRON;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      pose_ = pose;
      last_mode_ = mode;
      outcome_ = Outcome::kPlanning;
      text_ = mode == am_msgs::EeGoal::DIRECTION_FIXED ? "planning (position + direction)..." : "planning (position)...";
      dirty_ = true;
    }
    goal_pub_.publish(goal);
  }

  void onResult(const am_msgs::PlanResult::ConstPtr& r) {
    const bool planned = r->status == am_msgs::PlanResult::SUCCESS;
    const std::string text = planned ? goal_marker::plannedText(r->stats.arrival_time_s, r->stats.total_time_ms)
                                     : goal_marker::failedText(static_cast<int>(r->status), r->reason);
    std::lock_guard<std::mutex> lock(mutex_);
    outcome_ = planned ? Outcome::kPlanned : Outcome::kFailed;
    text_ = text;
    dirty_ = true;
  }

  void onTimer(const ros::TimerEvent&) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!dirty_) return;
    }
    redraw();
  }

  // ---- drawing ----
  void redraw() {
    Outcome outcome;
    std::string text;
    geometry_msgs::Pose pose;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      outcome = outcome_;
      text = text_;
      pose = pose_;
      dirty_ = false;
    }
    std_msgs::ColorRGBA c;
    c.a = 1.0f;
    switch (outcome) {
      // Light green / red: unlike the map voxels' saturated height colours, easy to find in a picture.
      case Outcome::kPlanned: c.r = 0.5f, c.g = 1.0f, c.b = 0.5f; break;
      case Outcome::kFailed: c.r = 1.0f, c.g = 0.45f, c.b = 0.45f; break;
      default: c.r = c.g = c.b = 0.6f; break;
    }
    visualization_msgs::InteractiveMarker im;
    im.header.frame_id = frame_id_;
    im.name = kName;
    im.description = "end-effector goal";
    im.pose = pose;
    im.scale = static_cast<float>(scale_);

    visualization_msgs::InteractiveMarkerControl body;
    body.name = "click_to_plan";
    body.interaction_mode = visualization_msgs::InteractiveMarkerControl::BUTTON;
    body.always_visible = true;
    visualization_msgs::Marker arrow;  // the approach direction, ending at the goal point
    arrow.type = visualization_msgs::Marker::ARROW;
    arrow.pose.orientation.w = 1.0;
    geometry_msgs::Point a, b;
    a.x = -0.6 * scale_;
    arrow.points = {a, b};
    arrow.scale.x = 0.06 * scale_;
    arrow.scale.y = 0.15 * scale_;
    arrow.scale.z = 0.2 * scale_;
    arrow.color = c;
    body.markers.push_back(arrow);
    visualization_msgs::Marker label;
    label.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    label.pose.orientation.w = 1.0;
    label.pose.position.z = 0.6 * scale_;
    label.scale.z = 0.4 * scale_;
    label.color = c;
    label.text = text.empty() ? "end-effector goal: right-click to plan" : text;
    body.markers.push_back(label);
    im.controls.push_back(body);

    const double s = std::sqrt(0.5);
    const double axes[3][4] = {{s, s, 0, 0}, {s, 0, s, 0}, {s, 0, 0, s}};  // w, x, y, z: x, z(=y up), y axes
    const char* names[3] = {"x", "z", "y"};
    for (int i = 0; i < 3; ++i) {
      visualization_msgs::InteractiveMarkerControl ctl;
      ctl.orientation.w = axes[i][0];
      ctl.orientation.x = axes[i][1];
      ctl.orientation.y = axes[i][2];
      ctl.orientation.z = axes[i][3];
      ctl.name = std::string("rotate_") + names[i];
      ctl.interaction_mode = visualization_msgs::InteractiveMarkerControl::ROTATE_AXIS;
      im.controls.push_back(ctl);
      ctl.name = std::string("move_") + names[i];
      ctl.interaction_mode = visualization_msgs::InteractiveMarkerControl::MOVE_AXIS;
      im.controls.push_back(ctl);
    }
    server_->insert(im, [this](const auto& fb) { onFeedback(fb); });
    menu_.apply(*server_, kName);
    server_->applyChanges();
  }

  std::string frame_id_;
  double scale_{0.35};
  std::string envelope_name_{"polyhedron"};
  Eigen::Vector3d position_{1.0, 0.0, 1.0};
  Eigen::Vector3d direction_{1.0, 0.0, 0.0};

  ros::Publisher goal_pub_;
  ros::Subscriber result_sub_;
  ros::Timer timer_;
  std::unique_ptr<interactive_markers::InteractiveMarkerServer> server_;
  interactive_markers::MenuHandler menu_;

  std::mutex mutex_;
  geometry_msgs::Pose pose_;
  uint8_t last_mode_{am_msgs::EeGoal::DIRECTION_FIXED};
  Outcome outcome_{Outcome::kIdle};
  std::string text_;
  bool dirty_{false};
};

}  // namespace am_planning

PLUGINLIB_EXPORT_CLASS(am_planning::GoalMarkerNodelet, nodelet::Nodelet)
