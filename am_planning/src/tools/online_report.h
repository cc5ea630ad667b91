// The JSON of am_bench_online: one summary per sensor (the figures of issue 18 §7), the flights
// one by one, and the map snapshots of one flight (for the map-growth figure).
#pragma once

#include <algorithm>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "online_flight.h"
#include "tool_json.h"

namespace am_planning::tools {

/// One world flown with one sensor, and its known-map baseline.
struct Flown {
  const World* world{nullptr};
  FlightRecord online;
  const FlightRecord* known{nullptr};
};

/// Success rate (% of the worlds the known-map planner solves), median t_ratio, counts.
struct Rates {
  int worlds{0}, known_solved{0}, succeeded{0};
  std::vector<double> t_ratio;

  void add(const Flown& f) {
    ++worlds;
    if (!f.known->success) return;
    ++known_solved;
    if (!f.online.success) return;
    ++succeeded;
    t_ratio.push_back(f.online.arrival_s / f.known->arrival_s);
  }
  std::string json() const {
    return "{\"worlds\": " + std::to_string(worlds) + ", \"known_solved\": " + std::to_string(known_solved) +
           ", \"succeeded\": " + std::to_string(succeeded) + ", \"success_rate\": " +
           jnum(known_solved ? 100.0 * succeeded / known_solved : NAN) +
           ", \"t_ratio_median\": " + jnum(median(t_ratio)) + "}";
  }
};

inline std::string countsJson(const std::map<std::string, int>& m) {
  std::string s = "{";
  for (const auto& [k, v] : m) s += (s.size() > 1 ? ", " : "") + jstr(k) + ": " + std::to_string(v);
  return s + "}";
}

inline std::string groupsJson(const std::map<std::string, Rates>& groups) {
  std::string s = "{";
  for (const auto& [k, v] : groups) s += (s.size() > 1 ? ", " : "") + jstr(k) + ": " + v.json();
  return s + "}";
}

/// The summary of one sensor's flights (issue 18 §7's keys first).
inline std::string sensorSummary(const std::vector<Flown>& flights) {
  Rates all;
  std::map<std::string, Rates> by_family, by_heading;
  std::map<std::string, int> outcomes;
  std::vector<double> replan_ms, insert_ms, sensor_ms, replans, in_flight_ms;
  int contacts = 0, contact_samples = 0, known_contacts = 0, into_unknown = 0, committed = 0, late = 0, refused = 0,
      no_commit = 0;
  double min_sep = TrajectoryAudit::kSeparationCap;
  for (const Flown& f : flights) {
    const FlightRecord& r = f.online;
    all.add(f);
    by_family[f.world->family].add(f);
    by_heading[r.heading_deg <= 45.0 ? "within_45deg" : "beyond_45deg"].add(f);
    ++outcomes[r.outcome];
    replan_ms.insert(replan_ms.end(), r.replan_ms.begin(), r.replan_ms.end());
    in_flight_ms.insert(in_flight_ms.end(), r.replan_in_flight_ms.begin(), r.replan_in_flight_ms.end());
    insert_ms.insert(insert_ms.end(), r.insert_ms.begin(), r.insert_ms.end());
    sensor_ms.insert(sensor_ms.end(), r.sensor_ms.begin(), r.sensor_ms.end());
    replans.push_back(r.replans);
    contacts += r.contact_samples > 0 ? 1 : 0;
    contact_samples += r.contact_samples;
    known_contacts += f.known->contact_samples > 0 ? 1 : 0;
    min_sep = std::min(min_sep, r.min_separation_m);
    into_unknown += r.committed_into_unknown;
    committed += r.committed;
    late += r.late;
    refused += r.refused;
    no_commit += r.no_commit;
  }
  double mean_replans = 0.0;
  for (double v : replans) mean_replans += v / std::max<size_t>(1, replans.size());
  std::ostringstream o;
  o << "{\"worlds\": " << all.worlds << ", \"success_rate\": " << jnum(all.known_solved ? 100.0 * all.succeeded / all.known_solved : NAN)
    << ", \"contacts\": " << contacts << ", \"committed_into_unknown\": " << into_unknown
    << ", \"t_ratio_median\": " << jnum(median(all.t_ratio)) << ", \"replans_per_flight\": " << jnum(mean_replans)
    << ", \"replan_ms_p50\": " << jnum(quantile(replan_ms, 0.5)) << ", \"replan_ms_p95\": " << jnum(quantile(replan_ms, 0.95))
    << ", \"replan_in_flight_ms_p95\": " << jnum(quantile(in_flight_ms, 0.95))
    << ", \"replans_in_flight\": " << in_flight_ms.size()
    << ", \"insert_ms_p95\": " << jnum(quantile(insert_ms, 0.95)) << ", \"sensor_ms_p95\": " << jnum(quantile(sensor_ms, 0.95))
    << ", \"known_solved\": " << all.known_solved << ", \"succeeded\": " << all.succeeded
    << ", \"contact_samples\": " << contact_samples << ", \"known_map_contacts\": " << known_contacts
    << ", \"min_separation_m\": " << jnum(min_sep) << ", \"committed\": " << committed
    << ", \"replans\": " << replan_ms.size() << ", \"replans_late\": " << late << ", \"replans_refused\": " << refused
    << ", \"replans_without_commit\": " << no_commit << ", \"replan_ms_max\": " << jnum(quantile(replan_ms, 1.0))
    << ", \"insert_ms_p50\": " << jnum(quantile(insert_ms, 0.5)) << ", \"insert_ms_max\": " << jnum(quantile(insert_ms, 1.0))
    << ", \"sensor_ms_p50\": " << jnum(quantile(sensor_ms, 0.5)) << ", \"sensor_ms_max\": " << jnum(quantile(sensor_ms, 1.0))
    << ", \"t_ratio_p95\": " << jnum(quantile(all.t_ratio, 0.95)) << ", \"outcomes\": " << countsJson(outcomes)
    << ", \"by_heading\": ";
  o << groupsJson(by_heading) << ", \"by_family\": " << groupsJson(by_family) << "}";
  return o.str();
}

inline std::string pointsJson(const std::vector<Eigen::Vector3d>& pts) {
  std::string s = "[";
  char b[96];
  for (size_t i = 0; i < pts.size(); ++i) {
    std::snprintf(b, sizeof b, "%s[%.3f, %.3f, %.3f]", i ? ", " : "", pts[i].x(), pts[i].y(), pts[i].z());
    s += b;
  }
  return s + "]";
}

inline std::string flightJson(const Flown& f, const std::string& sensor) {
  const FlightRecord& r = f.online;
  std::ostringstream o;
  o << "{\"world\": " << jstr(f.world->name) << ", \"family\": " << jstr(f.world->family) << ", \"seed\": " << f.world->seed
    << ", \"sensor\": " << jstr(sensor) << ", \"success\": " << (r.success ? "true" : "false")
    << ", \"outcome\": " << jstr(r.outcome) << ", \"reason\": " << jstr(r.reason) << ", \"heading_deg\": " << jnum(r.heading_deg)
    << ", \"arrival_s\": " << jnum(r.arrival_s) << ", \"known_success\": " << (f.known->success ? "true" : "false")
    << ", \"known_outcome\": " << jstr(f.known->outcome) << ", \"known_arrival_s\": " << jnum(f.known->arrival_s)
    << ", \"ee_error_m\": " << jnum(r.ee_error_m) << ", \"replans\": " << r.replans << ", \"late\": " << r.late
    << ", \"refused\": " << r.refused << ", \"without_commit\": " << r.no_commit << ", \"committed\": " << r.committed
    << ", \"committed_into_unknown\": " << r.committed_into_unknown << ", \"contact_samples\": " << r.contact_samples
    << ", \"min_separation_m\": " << jnum(r.min_separation_m) << ", \"sim_s\": " << jnum(r.sim_s) << ", \"replan_ms\": [";
  for (size_t i = 0; i < r.replan_ms.size(); ++i) o << (i ? ", " : "") << jnum(std::round(r.replan_ms[i] * 100) / 100);
  o << "]}";
  return o.str();
}

/// Three snapshots of the flight (the first commit, the middle one, the last) and its world.
inline std::string snapshotJson(const Flown& f, const std::string& sensor) {
  const World& w = *f.world;
  std::ostringstream o;
  o << "{\"world\": " << jstr(w.name) << ", \"sensor\": " << jstr(sensor) << ", \"success\": " << (f.online.success ? "true" : "false")
    << ", \"bounds_min\": " << jvec(w.map.bounds_min) << ", \"bounds_max\": " << jvec(w.map.bounds_max)
    << ", \"start\": " << jvec(w.request.start.position) << ", \"goal\": " << jvec(w.request.goal.position) << ", \"boxes\": [";
  for (size_t i = 0; i < w.map.boxes.size(); ++i) {
    const auto& b = w.map.boxes[i];
    o << (i ? ", " : "") << "{\"min\": " << jvec(b.min) << ", \"max\": " << jvec(b.max) << ", \"yaw\": " << jnum(b.yaw) << "}";
  }
  o << "], \"snapshots\": [";
  const auto& s = f.online.snapshots;
  std::vector<size_t> pick;
  if (!s.empty()) pick = {0, s.size() / 2, s.size() - 1};
  pick.erase(std::unique(pick.begin(), pick.end()), pick.end());
  for (size_t k = 0; k < pick.size(); ++k) {
    const Snapshot& p = s[pick[k]];
    std::vector<Eigen::Vector3d> free3;
    for (const auto& q : p.known_free) free3.emplace_back(q.x(), q.y(), p.position.z());
    o << (k ? ", " : "") << "{\"t\": " << jnum(p.t) << ", \"position\": " << jvec(p.position)
      << ", \"occupied\": " << pointsJson(p.occupied) << ", \"known_free\": " << pointsJson(free3)
      << ", \"committed\": " << pointsJson(p.committed) << ", \"optimistic\": " << pointsJson(p.optimistic) << "}";
  }
  o << "]}";
  return o.str();
}

}  // namespace am_planning::tools
