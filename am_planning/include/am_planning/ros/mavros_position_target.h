// Wire-compatible stand-in for mavros_msgs/PositionTarget (ROS 1), usable where the
// mavros_msgs package is not installed (Debian). Same type name, MD5 sum, definition and
// byte layout as the official message, so a roscpp publisher of this type connects to
// mavros' /mavros/setpoint_raw/local subscriber. The MD5 is recomputed from the official
// definition in test/ros/mavros_md5_msgtest.cpp; the definition text below is the one of
// mavros_msgs 1.21.0 (github.com/mavlink/mavros, msg/PositionTarget.msg) followed by its
// dependencies, exactly as gencpp emits it.
//
// Conventions on /mavros/setpoint_raw/local (REFERENCE.md §5): values in ENU (mavros
// converts to NED), coordinate_frame = FRAME_LOCAL_NED, type_mask bits IGNORE the field.
#pragma once

#include <geometry_msgs/Point.h>
#include <geometry_msgs/Vector3.h>
#include <std_msgs/Header.h>

#include <boost/shared_ptr.hpp>
#include <cstdint>

#include "am_planning/ros/wire_message.h"

namespace am_planning::mavros_wire {

struct PositionTarget {
  // coordinate_frame values
  static constexpr uint8_t FRAME_LOCAL_NED = 1;
  static constexpr uint8_t FRAME_LOCAL_OFFSET_NED = 7;
  static constexpr uint8_t FRAME_BODY_NED = 8;
  static constexpr uint8_t FRAME_BODY_OFFSET_NED = 9;
  // type_mask ignore bits
  static constexpr uint16_t IGNORE_PX = 1;
  static constexpr uint16_t IGNORE_PY = 2;
  static constexpr uint16_t IGNORE_PZ = 4;
  static constexpr uint16_t IGNORE_VX = 8;
  static constexpr uint16_t IGNORE_VY = 16;
  static constexpr uint16_t IGNORE_VZ = 32;
  static constexpr uint16_t IGNORE_AFX = 64;
  static constexpr uint16_t IGNORE_AFY = 128;
  static constexpr uint16_t IGNORE_AFZ = 256;
  static constexpr uint16_t FORCE = 512;
  static constexpr uint16_t IGNORE_YAW = 1024;
  static constexpr uint16_t IGNORE_YAW_RATE = 2048;

  std_msgs::Header header;
  uint8_t coordinate_frame{FRAME_LOCAL_NED};
  uint16_t type_mask{0};
  geometry_msgs::Point position;           ///< m, ENU
  geometry_msgs::Vector3 velocity;         ///< m/s, ENU
  geometry_msgs::Vector3 acceleration_or_force;  ///< m/s^2, ENU (FORCE bit clear)
  float yaw{0.0f};                         ///< rad, ENU (from +x east, counter-clockwise)
  float yaw_rate{0.0f};                    ///< rad/s

  using Ptr = boost::shared_ptr<PositionTarget>;
  using ConstPtr = boost::shared_ptr<const PositionTarget>;

  /// The fields in wire order (AM_WIRE_MESSAGE's serializer).
  template <typename Stream, typename Self>
  static void wireFields(Stream& s, Self& m) {
    s.next(m.header);
    s.next(m.coordinate_frame);
    s.next(m.type_mask);
    s.next(m.position);
    s.next(m.velocity);
    s.next(m.acceleration_or_force);
    s.next(m.yaw);
    s.next(m.yaw_rate);
  }
};

/// type_mask with nothing ignored and FORCE clear: position + velocity + acceleration
/// (not force) + yaw + yaw rate, as the bridge streams them. (Not an official constant.)
constexpr uint16_t kMaskPosVelAccYawYawRate = 0;

/// The genmsg MD5 of mavros_msgs/PositionTarget (checked against the official text in a test).
constexpr const char* kPositionTargetMD5 = "dedb0081aaf8cb20209737746bb49117";

/// The full definition text, exactly as gencpp emits it (checked by the MD5 test).
constexpr const char* kPositionTargetDefinition =
    "# Message for SET_POSITION_TARGET_LOCAL_NED\n"
    "#\n"
    "# Some complex system requires all feautures that mavlink\n"
    "# message provide. See issue #402.\n"
    "\n"
    "std_msgs/Header header\n"
    "\n"
    "uint8 coordinate_frame\n"
    "uint8 FRAME_LOCAL_NED = 1\n"
    "uint8 FRAME_LOCAL_OFFSET_NED = 7\n"
    "uint8 FRAME_BODY_NED = 8\n"
    "uint8 FRAME_BODY_OFFSET_NED = 9\n"
    "\n"
    "uint16 type_mask\n"
    "uint16 IGNORE_PX = 1\t# Position ignore flags\n"
    "uint16 IGNORE_PY = 2\n"
    "uint16 IGNORE_PZ = 4\n"
    "uint16 IGNORE_VX = 8\t# Velocity vector ignore flags\n"
    "uint16 IGNORE_VY = 16\n"
    "uint16 IGNORE_VZ = 32\n"
    "uint16 IGNORE_AFX = 64\t# Acceleration/Force vector ignore flags\n"
    "uint16 IGNORE_AFY = 128\n"
    "uint16 IGNORE_AFZ = 256\n"
    "uint16 FORCE = 512\t# Force in af vector flag\n"
    "uint16 IGNORE_YAW = 1024\n"
    "uint16 IGNORE_YAW_RATE = 2048\n"
    "\n"
    "geometry_msgs/Point position\n"
    "geometry_msgs/Vector3 velocity\n"
    "geometry_msgs/Vector3 acceleration_or_force\n"
    "float32 yaw\n"
    "float32 yaw_rate\n"
    "\n"
    AM_WIRE_STD_MSGS_HEADER_DEFINITION
    "================================================================================\n"
    "MSG: geometry_msgs/Point\n"
    "# This contains the position of a point in free space\n"
    "float64 x\n"
    "float64 y\n"
    "float64 z\n"
    "\n"
    "================================================================================\n"
    "MSG: geometry_msgs/Vector3\n"
    "# This represents a vector in free space. \n"
    "# It is only meant to represent a direction. Therefore, it does not\n"
    "# make sense to apply a translation to it (e.g., when applying a \n"
    "# generic rigid transformation to a Vector3, tf2 will only apply the\n"
    "# rotation). If you want your data to be translatable too, use the\n"
    "# geometry_msgs/Point message instead.\n"
    "\n"
    "float64 x\n"
    "float64 y\n"
    "float64 z\n";

}  // namespace am_planning::mavros_wire

AM_WIRE_MESSAGE(am_planning::mavros_wire::PositionTarget, "mavros_msgs/PositionTarget",
                am_planning::mavros_wire::kPositionTargetMD5, 0xdedb0081aaf8cb20ULL, 0x209737746bb49117ULL,
                am_planning::mavros_wire::kPositionTargetDefinition)
