// The goal marker's text rounds its figures for a person (issue 17): no roscore needed.
#include <gtest/gtest.h>

#include <limits>

#include "am_planning/nodelets/goal_marker/goal_text.h"

namespace am_planning::goal_marker {

TEST(GoalText, ThreeSignificantDigitsWithoutExponent) {
  EXPECT_EQ(roundedFigure(9.05166), "9.05");
  EXPECT_EQ(roundedFigure(19.5223), "19.5");
  EXPECT_EQ(roundedFigure(123.456), "123");
  EXPECT_EQ(roundedFigure(1234.5), "1234");  // at least the integer part, never 1.23e+03
  EXPECT_EQ(roundedFigure(0.012345), "0.0123");
  EXPECT_EQ(roundedFigure(0.0), "0");
  EXPECT_EQ(roundedFigure(-2.5), "-2.50");
  EXPECT_EQ(roundedFigure(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(roundedFigure(std::numeric_limits<double>::infinity()), "inf");
}

TEST(GoalText, PlannedAndFailed) {
  EXPECT_EQ(plannedText(9.05166, 19.5223), "planned: T 9.05 s, plan 19.5 ms");
  EXPECT_EQ(failedText(3, "goal point occupied"), "failed (3): goal point occupied");
}

}  // namespace am_planning::goal_marker
