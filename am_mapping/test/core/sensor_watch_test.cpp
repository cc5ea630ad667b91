// SensorWatch (issue 18): the cloud input's state for ~sensor_status.
#include <gtest/gtest.h>

#include "am_mapping/sensor_watch.h"

using namespace am_mapping;

TEST(SensorWatch, WaitingOkTimeoutDropping) {
  SensorWatch w(1.0);
  SensorReport r = w.report(10.0);
  EXPECT_EQ(r.state, SensorState::kWaiting);
  EXPECT_DOUBLE_EQ(r.last_cloud_age, -1.0);
  w.received(10.0);
  EXPECT_EQ(w.report(10.1).state, SensorState::kWaiting);  // queued, not processed yet
  w.inserted(10.2, 10.0);
  r = w.report(10.5);
  EXPECT_EQ(r.state, SensorState::kOk);
  EXPECT_TRUE(r.reason.empty());
  EXPECT_NEAR(r.last_cloud_age, 0.5, 1e-12);
  EXPECT_EQ(r.inserted, 1u);
  r = w.report(11.3);  // silent for 1.1 s
  EXPECT_EQ(r.state, SensorState::kTimeout);
  EXPECT_NE(r.reason.find("no cloud inserted for"), std::string::npos) << r.reason;
  w.received(11.4);
  w.dropped(11.5, "stamped 3 s in the past");
  r = w.report(11.6);
  EXPECT_EQ(r.state, SensorState::kDropping);
  EXPECT_NE(r.reason.find("stamped 3 s in the past"), std::string::npos) << r.reason;
  EXPECT_EQ(r.dropped, 1u);
  EXPECT_EQ(w.report(12.6).state, SensorState::kTimeout);  // the drops stopped too
  w.received(12.7);
  w.inserted(12.8, 12.7);
  EXPECT_EQ(w.report(12.9).state, SensorState::kOk);
  // A clock jump back: the insertion "in the future" is not recent.
  EXPECT_EQ(w.report(5.0).state, SensorState::kTimeout);
}

TEST(SensorWatch, NeverInsertedButRefused) {
  SensorWatch w(1.0);
  w.received(1.0);
  w.dropped(1.0, "all 12 points invalid (NaN/Inf)");
  SensorReport r = w.report(1.5);
  EXPECT_EQ(r.state, SensorState::kDropping);
  EXPECT_DOUBLE_EQ(r.last_cloud_age, -1.0);
  r = w.report(3.0);
  EXPECT_EQ(r.state, SensorState::kTimeout);
  EXPECT_NE(r.reason.find("no cloud inserted yet"), std::string::npos) << r.reason;
  EXPECT_STREQ(toString(SensorState::kDropping), "DROPPING");
}
