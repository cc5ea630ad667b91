// The text the goal marker shows beside the end-effector goal in RViz: figures rounded for a
// person to read (three significant digits, never an exponent), e.g. "planned: T 9.05 s, plan
// 19.5 ms". ROS-free so that a message test can check it without a roscore.
#pragma once

#include <string>

namespace am_planning::goal_marker {

/// `value` with three significant digits in fixed notation: 9.05166 -> "9.05", 19.5223 ->
/// "19.5", 1234.4 -> "1234" (at least the integer part), 0.01234 -> "0.0123"; "nan" / "inf" as such.
std::string roundedFigure(double value);

/// "planned: T <arrival> s, plan <plan time> ms", each figure roundedFigure().
std::string plannedText(double arrival_time_s, double plan_time_ms);

/// "failed (<status>): <reason>".
std::string failedText(int status, const std::string& reason);

}  // namespace am_planning::goal_marker
