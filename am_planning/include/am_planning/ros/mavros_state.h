// Wire-compatible stand-in for mavros_msgs/State (ROS 1), for the simulator's
// /mavros/state where mavros_msgs is not installed. Same type name, MD5 sum, definition
// and byte layout as mavros_msgs 1.21.0 (github.com/mavlink/mavros, msg/State.msg);
// the MD5 is recomputed from the official text in test/ros/mavros_md5_msgtest.cpp.
#pragma once

#include <std_msgs/Header.h>

#include <boost/shared_ptr.hpp>
#include <cstdint>
#include <string>

#include "am_planning/ros/wire_message.h"

namespace am_planning::mavros_wire {

struct State {
  // The PX4 mode strings the simulator uses (a subset of the official constants).
  static constexpr const char* MODE_PX4_OFFBOARD = "OFFBOARD";
  static constexpr const char* MODE_PX4_LOITER = "AUTO.LOITER";
  static constexpr const char* MODE_PX4_POSITION = "POSCTL";

  std_msgs::Header header;
  uint8_t connected{0};
  uint8_t armed{0};
  uint8_t guided{0};
  uint8_t manual_input{0};
  std::string mode;
  uint8_t system_status{0};  ///< MAV_STATE (4 = ACTIVE)

  using Ptr = boost::shared_ptr<State>;
  using ConstPtr = boost::shared_ptr<const State>;

  /// The fields in wire order (AM_WIRE_MESSAGE's serializer).
  template <typename Stream, typename Self>
  static void wireFields(Stream& s, Self& m) {
    s.next(m.header);
    s.next(m.connected);
    s.next(m.armed);
    s.next(m.guided);
    s.next(m.manual_input);
    s.next(m.mode);
    s.next(m.system_status);
  }
};

constexpr const char* kStateMD5 = "65cd0a9fff993b062b91e354554ec7e9";

/// The full definition text, exactly as gencpp emits it (checked by the MD5 test).
constexpr const char* kStateDefinition =
    "# Current autopilot state\n"
    "#\n"
    "# Known modes listed here:\n"
    "# http://wiki.ros.org/mavros/CustomModes\n"
    "#\n"
    "# For system_status values\n"
    "# see https://mavlink.io/en/messages/common.html#MAV_STATE\n"
    "#\n"
    "\n"
    "std_msgs/Header header\n"
    "bool connected\n"
    "bool armed\n"
    "bool guided\n"
    "bool manual_input\n"
    "string mode\n"
    "uint8 system_status\n"
    "\n"
    "string MODE_APM_PLANE_MANUAL = MANUAL\n"
    "string MODE_APM_PLANE_CIRCLE = CIRCLE\n"
    "string MODE_APM_PLANE_STABILIZE = STABILIZE\n"
    "string MODE_APM_PLANE_TRAINING = TRAINING\n"
    "string MODE_APM_PLANE_ACRO = ACRO\n"
    "string MODE_APM_PLANE_FBWA = FBWA\n"
    "string MODE_APM_PLANE_FBWB = FBWB\n"
    "string MODE_APM_PLANE_CRUISE = CRUISE\n"
    "string MODE_APM_PLANE_AUTOTUNE = AUTOTUNE\n"
    "string MODE_APM_PLANE_AUTO = AUTO\n"
    "string MODE_APM_PLANE_RTL = RTL\n"
    "string MODE_APM_PLANE_LOITER = LOITER\n"
    "string MODE_APM_PLANE_LAND = LAND\n"
    "string MODE_APM_PLANE_GUIDED = GUIDED\n"
    "string MODE_APM_PLANE_INITIALISING = INITIALISING\n"
    "string MODE_APM_PLANE_QSTABILIZE = QSTABILIZE\n"
    "string MODE_APM_PLANE_QHOVER = QHOVER\n"
    "string MODE_APM_PLANE_QLOITER = QLOITER\n"
    "string MODE_APM_PLANE_QLAND = QLAND\n"
    "string MODE_APM_PLANE_QRTL = QRTL\n"
    "\n"
    "string MODE_APM_COPTER_STABILIZE = STABILIZE\n"
    "string MODE_APM_COPTER_ACRO = ACRO\n"
    "string MODE_APM_COPTER_ALT_HOLD = ALT_HOLD\n"
    "string MODE_APM_COPTER_AUTO = AUTO\n"
    "string MODE_APM_COPTER_GUIDED = GUIDED\n"
    "string MODE_APM_COPTER_LOITER = LOITER\n"
    "string MODE_APM_COPTER_RTL = RTL\n"
    "string MODE_APM_COPTER_CIRCLE = CIRCLE\n"
    "string MODE_APM_COPTER_POSITION = POSITION\n"
    "string MODE_APM_COPTER_LAND = LAND\n"
    "string MODE_APM_COPTER_OF_LOITER = OF_LOITER\n"
    "string MODE_APM_COPTER_DRIFT = DRIFT\n"
    "string MODE_APM_COPTER_SPORT = SPORT\n"
    "string MODE_APM_COPTER_FLIP = FLIP\n"
    "string MODE_APM_COPTER_AUTOTUNE = AUTOTUNE\n"
    "string MODE_APM_COPTER_POSHOLD = POSHOLD\n"
    "string MODE_APM_COPTER_BRAKE = BRAKE\n"
    "string MODE_APM_COPTER_THROW = THROW\n"
    "string MODE_APM_COPTER_AVOID_ADSB = AVOID_ADSB\n"
    "string MODE_APM_COPTER_GUIDED_NOGPS = GUIDED_NOGPS\n"
    "\n"
    "string MODE_APM_ROVER_MANUAL = MANUAL\n"
    "string MODE_APM_ROVER_LEARNING = LEARNING\n"
    "string MODE_APM_ROVER_STEERING = STEERING\n"
    "string MODE_APM_ROVER_HOLD = HOLD\n"
    "string MODE_APM_ROVER_AUTO = AUTO\n"
    "string MODE_APM_ROVER_RTL = RTL\n"
    "string MODE_APM_ROVER_GUIDED = GUIDED\n"
    "string MODE_APM_ROVER_INITIALISING = INITIALISING\n"
    "\n"
    "string MODE_PX4_MANUAL = MANUAL\n"
    "string MODE_PX4_ACRO = ACRO\n"
    "string MODE_PX4_ALTITUDE = ALTCTL\n"
    "string MODE_PX4_POSITION = POSCTL\n"
    "string MODE_PX4_OFFBOARD = OFFBOARD\n"
    "string MODE_PX4_STABILIZED = STABILIZED\n"
    "string MODE_PX4_RATTITUDE = RATTITUDE\n"
    "string MODE_PX4_MISSION = AUTO.MISSION\n"
    "string MODE_PX4_LOITER = AUTO.LOITER\n"
    "string MODE_PX4_RTL = AUTO.RTL\n"
    "string MODE_PX4_LAND = AUTO.LAND\n"
    "string MODE_PX4_RTGS = AUTO.RTGS\n"
    "string MODE_PX4_READY = AUTO.READY\n"
    "string MODE_PX4_TAKEOFF = AUTO.TAKEOFF\n"
    "\n"
    AM_WIRE_STD_MSGS_HEADER_DEFINITION;

}  // namespace am_planning::mavros_wire

AM_WIRE_MESSAGE(am_planning::mavros_wire::State, "mavros_msgs/State", am_planning::mavros_wire::kStateMD5,
                0x65cd0a9fff993b06ULL, 0x2b91e354554ec7e9ULL, am_planning::mavros_wire::kStateDefinition)
