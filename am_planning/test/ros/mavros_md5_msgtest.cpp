// The wire-compatible mavros_msgs types: MD5 recomputed from the official .msg text
// (test/ros/mavros_msgs/, genmsg rules), definition text, and a byte-level round trip.
#include <geometry_msgs/Point.h>
#include <geometry_msgs/Vector3.h>
#include <gtest/gtest.h>
#include <ros/serialization.h>
#include <std_msgs/Header.h>

#include "am_planning/ros/mavros_position_target.h"
#include "am_planning/ros/mavros_state.h"
#include "mavros_md5.h"

using am_planning::mavros_wire::PositionTarget;
using am_planning::mavros_wire::State;
namespace mt = ros::message_traits;

namespace {

am_test::MsgResolver resolver() {
  return am_test::MsgResolver({{"std_msgs", AM_STD_MSGS_MSG_DIR},
                               {"geometry_msgs", AM_GEOMETRY_MSGS_MSG_DIR},
                               {"mavros_msgs", AM_MAVROS_MSGS_TEST_DIR}});
}

/// gencpp's full definition (genmsg.gentools.compute_full_text): the message text, then
/// each dependency after a separator line, the final newline dropped; gencpp then ends
/// every line of that text with "\n".
std::string fullDefinition(const std::string& type, const std::vector<std::string>& deps) {
  const am_test::MsgResolver r = resolver();
  std::string text = r.text(type) + "\n";
  for (const auto& d : deps) text += std::string(80, '=') + "\nMSG: " + d + "\n" + r.text(d) + "\n";
  text.pop_back();
  return text + "\n";
}

}  // namespace

TEST(MavrosMd5, Md5ImplementationMatchesRfc1321) {
  EXPECT_EQ(am_test::md5Hex(""), "d41d8cd98f00b204e9800998ecf8427e");
  EXPECT_EQ(am_test::md5Hex("The quick brown fox jumps over the lazy dog"), "9e107d9d372bb6826bd81d3542a419d6");
  EXPECT_EQ(am_test::md5Hex(std::string(1000, 'a')), "cabe45dcc9ae5b66ba86600cca6b8ba8");
}

TEST(MavrosMd5, CanonicalTextReproducesInstalledMessages) {
  // The same computation on messages that ARE installed must give roscpp's own MD5 sums.
  const am_test::MsgResolver r = resolver();
  EXPECT_EQ(r.md5("std_msgs/Header"), mt::MD5Sum<std_msgs::Header>::value());
  EXPECT_EQ(r.md5("geometry_msgs/Point"), mt::MD5Sum<geometry_msgs::Point>::value());
  EXPECT_EQ(r.md5("geometry_msgs/Vector3"), mt::MD5Sum<geometry_msgs::Vector3>::value());
}

TEST(MavrosMd5, PositionTargetMatchesTheOfficialDefinition) {
  const std::string computed = resolver().md5("mavros_msgs/PositionTarget");
  EXPECT_EQ(computed, mt::MD5Sum<PositionTarget>::value());
  EXPECT_EQ(computed, "dedb0081aaf8cb20209737746bb49117");  // as published by mavros_msgs 1.x
  EXPECT_STREQ(mt::DataType<PositionTarget>::value(), "mavros_msgs/PositionTarget");
  EXPECT_EQ(std::string(mt::Definition<PositionTarget>::value()),
            fullDefinition("mavros_msgs/PositionTarget",
                           {"std_msgs/Header", "geometry_msgs/Point", "geometry_msgs/Vector3"}));
  char hex[33];
  std::snprintf(hex, sizeof(hex), "%016lx%016lx", static_cast<unsigned long>(mt::MD5Sum<PositionTarget>::static_value1),
                static_cast<unsigned long>(mt::MD5Sum<PositionTarget>::static_value2));
  EXPECT_EQ(computed, hex);
}

TEST(MavrosMd5, StateMatchesTheOfficialDefinition) {
  const std::string computed = resolver().md5("mavros_msgs/State");
  EXPECT_EQ(computed, mt::MD5Sum<State>::value());
  EXPECT_EQ(computed, "65cd0a9fff993b062b91e354554ec7e9");
  EXPECT_STREQ(mt::DataType<State>::value(), "mavros_msgs/State");
  EXPECT_EQ(std::string(mt::Definition<State>::value()), fullDefinition("mavros_msgs/State", {"std_msgs/Header"}));
  char hex[33];
  std::snprintf(hex, sizeof(hex), "%016lx%016lx", static_cast<unsigned long>(mt::MD5Sum<State>::static_value1),
                static_cast<unsigned long>(mt::MD5Sum<State>::static_value2));
  EXPECT_EQ(computed, hex);
}

TEST(MavrosMd5, PositionTargetWireLayout) {
  PositionTarget m;
  m.header.seq = 3;
  m.header.stamp = ros::Time(10, 20);
  m.header.frame_id = "map";
  m.coordinate_frame = PositionTarget::FRAME_LOCAL_NED;
  m.type_mask = PositionTarget::IGNORE_YAW_RATE | PositionTarget::IGNORE_AFZ;
  m.position.x = 1.5;
  m.velocity.y = -0.25;
  m.acceleration_or_force.z = 0.125;
  m.yaw = 0.5f;
  m.yaw_rate = -0.75f;
  const uint32_t n = ros::serialization::serializationLength(m);
  // header (4 + 8 + 4 + 3) + 1 + 2 + 3 * 24 + 2 * 4
  EXPECT_EQ(n, 19u + 1u + 2u + 72u + 8u);
  std::vector<uint8_t> buf(n);
  ros::serialization::OStream os(buf.data(), n);
  ros::serialization::serialize(os, m);
  EXPECT_EQ(buf[19], 1u);                          // coordinate_frame
  EXPECT_EQ(buf[20] | (buf[21] << 8), 2048 | 256);  // type_mask, little endian
  PositionTarget back;
  ros::serialization::IStream is(buf.data(), n);
  ros::serialization::deserialize(is, back);
  EXPECT_EQ(back.header.frame_id, "map");
  EXPECT_EQ(back.header.stamp, ros::Time(10, 20));
  EXPECT_EQ(back.type_mask, m.type_mask);
  EXPECT_DOUBLE_EQ(back.position.x, 1.5);
  EXPECT_DOUBLE_EQ(back.velocity.y, -0.25);
  EXPECT_DOUBLE_EQ(back.acceleration_or_force.z, 0.125);
  EXPECT_FLOAT_EQ(back.yaw, 0.5f);
  EXPECT_FLOAT_EQ(back.yaw_rate, -0.75f);
}

TEST(MavrosMd5, StateRoundTrip) {
  State s;
  s.connected = 1;
  s.armed = 1;
  s.guided = 1;
  s.mode = State::MODE_PX4_OFFBOARD;
  s.system_status = 4;
  const uint32_t n = ros::serialization::serializationLength(s);
  EXPECT_EQ(n, 16u + 4u + 4u + 8u + 1u);  // empty header, 4 bools, "OFFBOARD", uint8
  std::vector<uint8_t> buf(n);
  ros::serialization::OStream os(buf.data(), n);
  ros::serialization::serialize(os, s);
  State back;
  ros::serialization::IStream is(buf.data(), n);
  ros::serialization::deserialize(is, back);
  EXPECT_EQ(back.mode, "OFFBOARD");
  EXPECT_EQ(back.armed, 1u);
  EXPECT_EQ(back.manual_input, 0u);
  EXPECT_EQ(back.system_status, 4u);
}
