// Planning helpers shared by the command-line tools (am_plan, am_bench_planner,
// am_bench_families, am_bench_random_worlds): the envelope's name in their outputs, and a
// case planned `runs` times with the timings of every run.
#pragma once

#include <vector>

#include "am_mapping/occupancy_map.h"
#include "am_planning/planner/planner.h"

namespace am_planning::tools {

inline const char* envelopeName(Envelope e) { return e == Envelope::kSphere ? "sphere" : "polyhedron"; }

/// One benchmarked case: the last result and the timings (ms) of every run.
struct Measured {
  PlanResult res;
  std::vector<double> corridor_ms, nlp_ms, total_ms, audit_ms;
};

inline Measured measure(const CoupledPlanner& planner, const PlanRequest& request, const am_mapping::OccupancyMap& map,
                        int runs) {
  Measured m;
  for (int r = 0; r < runs; ++r) {
    m.res = planner.plan(request, map);
    m.corridor_ms.push_back(m.res.stats.corridor_time_ms);
    m.nlp_ms.push_back(m.res.stats.nlp_time_ms);
    m.total_ms.push_back(m.res.stats.total_time_ms);
    m.audit_ms.push_back(m.res.stats.audit_time_ms);
  }
  return m;
}

}  // namespace am_planning::tools
