// The corridor a plan used, as a message and as RViz markers in the planning nodelet's
// configured colour. Thin wrapper over am_mapping's ROS conversions. ROS side only.
#pragma once

#include <am_msgs/Corridor.h>
#include <ros/time.h>
#include <visualization_msgs/MarkerArray.h>

#include <string>

#include "am_mapping/corridor_builder.h"
#include "am_planning/nodelets/planning/planning_config.h"

namespace am_planning::ros_adapter {

/// The polyhedra and the searched path (empty when the corridor search failed).
am_msgs::Corridor corridorToMsg(const am_mapping::CorridorResult& corridor, const std::string& frame_id,
                                const ros::Time& stamp);

/// Faces (corridor_color at corridor_face_alpha) and edges (corridor_color) of every
/// polyhedron, and the searched path; starts with a DELETEALL.
visualization_msgs::MarkerArray corridorMarkers(const am_mapping::CorridorResult& corridor,
                                                const VisualizationConfig& viz, const std::string& frame_id,
                                                const ros::Time& stamp);

}  // namespace am_planning::ros_adapter
