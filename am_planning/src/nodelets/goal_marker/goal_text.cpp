// Goal marker text: rounded figures (goal_text.h).
#include "am_planning/nodelets/goal_marker/goal_text.h"

#include <cmath>
#include <cstdio>

namespace am_planning::goal_marker {

std::string roundedFigure(double value) {
  if (!std::isfinite(value)) return std::isnan(value) ? "nan" : (value > 0 ? "inf" : "-inf");
  const double magnitude = std::abs(value);
  // Decimals for three significant digits: 2 below 10, 1 below 100, none from 100 up; more
  // for values below 1 (0.0123), so that a small figure never reads as 0.
  int decimals = 0;
  if (magnitude > 0.0 && magnitude < 100.0) {
    decimals = 2 - static_cast<int>(std::floor(std::log10(magnitude)));
    if (decimals < 0) decimals = 0;
    if (decimals > 9) decimals = 9;
  }
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, value);
  return buf;
}

std::string plannedText(double arrival_time_s, double plan_time_ms) {
  return "planned: T " + roundedFigure(arrival_time_s) + " s, plan " + roundedFigure(plan_time_ms) + " ms";
}

std::string failedText(int status, const std::string& reason) {
  return "failed (" + std::to_string(status) + "): " + reason;
}

}  // namespace am_planning::goal_marker
