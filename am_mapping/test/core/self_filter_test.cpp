// SelfFilter (issue 18): the robot's bodies (sphere, oriented box, capsule; each in its own
// frame, grown by a margin) removed from clouds; the fast bounding-sphere rejection keeps the
// exact answer.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "am_mapping/self_filter.h"

using namespace am_mapping;

namespace {

SelfBody sphere(const std::string& name, const std::string& frame, const Eigen::Vector3d& c, double r, double margin) {
  SelfBody b;
  b.name = name;
  b.frame = frame;
  b.shape = SelfBodyShape::kSphere;
  b.centre = c;
  b.radius = r;
  b.margin = margin;
  return b;
}

SelfBody box(const std::string& name, const std::string& frame, const Eigen::Vector3d& half, double yaw, double margin) {
  SelfBody b;
  b.name = name;
  b.frame = frame;
  b.shape = SelfBodyShape::kBox;
  b.half_extents = half;
  b.rotation = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  b.margin = margin;
  return b;
}

SelfBody capsule(const std::string& name, const std::string& frame, const Eigen::Vector3d& a, const Eigen::Vector3d& bb,
                 double r, double margin) {
  SelfBody b;
  b.name = name;
  b.frame = frame;
  b.shape = SelfBodyShape::kCapsule;
  b.a = a;
  b.b = bb;
  b.radius = r;
  b.margin = margin;
  return b;
}

Eigen::Isometry3d pose(const Eigen::Vector3d& t, double yaw = 0.0, double pitch = 0.0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  T.translation() = t;
  return T;
}

}  // namespace

TEST(SelfFilter, ShapesWithMarginsInTheirFrames) {
  // base_link at (1, 0, 1) yawed 90 deg; the arm link pitched down by 90 deg below it.
  const SelfFilter f({box("body", "base_link", {0.2, 0.1, 0.05}, 0.0, 0.05),
                      capsule("link", "arm", {0, 0, 0}, {0.3, 0, 0}, 0.02, 0.03),
                      sphere("tool", "arm", {0.3, 0, 0}, 0.04, 0.01)});
  ASSERT_EQ(f.frames().size(), 2u);
  EXPECT_EQ(f.frames()[0], "base_link");
  EXPECT_EQ(f.frames()[1], "arm");
  const Eigen::Isometry3d T_base = pose({1, 0, 1}, M_PI / 2);
  const Eigen::Isometry3d T_arm = T_base * pose({0, 0, -0.1}, 0.0, M_PI / 2);  // link along world -z
  const std::vector<Eigen::Vector3d> on = {
      {1.0, 0.0, 1.0},            // body centre
      {1.0 + 0.149, 0.0, 1.0},    // body x is world y after the yaw: half 0.1 + margin 0.05
      {1.0, 0.249, 1.0},          // body local x half 0.2 + 0.05 along world y
      {1.0, 0.0, 0.8},            // on the link (0.2 below base_link ... -0.4)
      {1.0 + 0.049, 0.0, 0.75},   // link radius 0.02 + margin 0.03
      {1.0, 0.0, 0.6 - 0.045},    // tool sphere: link end at z = 0.6, radius 0.04 + 0.01
  };
  const std::vector<Eigen::Vector3d> off = {
      {1.0 + 0.151, 0.0, 1.0}, {1.0, 0.251, 1.0}, {1.0 + 0.051, 0.0, 0.75}, {1.0, 0.0, 0.6 - 0.0501},
      {1.0, 0.0, 1.101},  // above the body: z half 0.05 + margin 0.05
      {3.0, 3.0, 3.0}, {1.0, 0.0, 0.5},
  };
  std::vector<Eigen::Vector3d> pts = on;
  pts.insert(pts.end(), off.begin(), off.end());
  const SelfFilterResult r = f.filter(pts, {T_base, T_arm});
  EXPECT_EQ(r.removed, on.size());
  ASSERT_EQ(r.kept.size(), off.size());
  for (std::size_t i = 0; i < r.kept.size(); ++i) EXPECT_TRUE(r.kept[i].isApprox(pts[on.size() + i])) << i;
}

TEST(SelfFilter, AgreesWithBruteForceAndKeepsNonFinitePoints) {
  std::vector<SelfBody> bodies = {box("b", "f0", {0.1, 0.2, 0.05}, 0.4, 0.02), capsule("c", "f1", {0, 0, 0}, {0, 0, -0.4}, 0.03, 0.05),
                                  sphere("s", "f1", {0.1, 0.0, -0.4}, 0.05, 0.0), sphere("far", "f2", {0, 0, 0}, 0.1, 0.1)};
  const SelfFilter f(bodies);
  const std::vector<Eigen::Isometry3d> poses = {pose({0, 0, 1}, 0.3), pose({0.1, 0.05, 0.9}, -0.5, 0.7), pose({2, -1, 0.5})};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.7, 0.7);
  std::vector<Eigen::Vector3d> pts;  // around the first three bodies, around the far one
  for (int i = 0; i < 20000; ++i) pts.emplace_back(u(rng), u(rng), 0.9 + u(rng));
  for (int i = 0; i < 5000; ++i) pts.emplace_back(2.0 + 0.4 * u(rng), -1.0 + 0.4 * u(rng), 0.5 + 0.4 * u(rng));
  pts.emplace_back(std::numeric_limits<double>::quiet_NaN(), 0.0, 1.0);
  pts.emplace_back(0.0, std::numeric_limits<double>::infinity(), 1.0);
  // Brute force: the definitions, point by point, in each body's frame.
  auto inside = [&](const Eigen::Vector3d& q) {
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      const SelfBody& b = bodies[i];
      const Eigen::Vector3d l = poses[i == 0 ? 0 : i == 3 ? 2 : 1].inverse() * q;
      if (b.shape == SelfBodyShape::kSphere && (l - b.centre).norm() <= b.radius + b.margin) return true;
      if (b.shape == SelfBodyShape::kBox &&
          ((b.rotation.transpose() * (l - b.centre)).cwiseAbs().array() <= (b.half_extents.array() + b.margin)).all())
        return true;
      if (b.shape == SelfBodyShape::kCapsule) {
        const Eigen::Vector3d ab = b.b - b.a;
        const double t = std::clamp((l - b.a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
        if ((l - b.a - t * ab).norm() <= b.radius + b.margin) return true;
      }
    }
    return false;
  };
  std::size_t expected_removed = 0;
  std::vector<Eigen::Vector3d> expected_kept;
  for (const auto& q : pts) {
    if (q.allFinite() && inside(q)) ++expected_removed;
    else expected_kept.push_back(q);
  }
  const SelfFilterResult r = f.filter(pts, poses);
  EXPECT_GT(expected_removed, 500u);  // the sample does hit the bodies
  EXPECT_EQ(r.removed, expected_removed);
  ASSERT_EQ(r.kept.size(), expected_kept.size());
  EXPECT_FALSE(r.kept[r.kept.size() - 2].allFinite());  // NaN / Inf kept, in order, for the map to skip
  EXPECT_FALSE(r.kept.back().allFinite());
}

TEST(SelfFilter, NoBodiesKeepsAll) {
  const SelfFilter f({});
  EXPECT_TRUE(f.empty());
  const SelfFilterResult r = f.filter({{0, 0, 0}, {1, 1, 1}}, {});
  EXPECT_EQ(r.removed, 0u);
  EXPECT_EQ(r.kept.size(), 2u);
}

TEST(SelfFilter, RefusesBadBodiesAndPoseCounts) {
  EXPECT_THROW(SelfFilter({sphere("s", "f", {0, 0, 0}, 0.0, 0.1)}), std::invalid_argument);   // radius 0
  EXPECT_THROW(SelfFilter({sphere("s", "", {0, 0, 0}, 0.1, 0.1)}), std::invalid_argument);    // no frame
  EXPECT_THROW(SelfFilter({sphere("s", "f", {0, 0, 0}, 0.1, -0.1)}), std::invalid_argument);  // margin < 0
  EXPECT_THROW(SelfFilter({box("b", "f", {0.1, 0.0, 0.1}, 0.0, 0.0)}), std::invalid_argument);  // flat box
  SelfBody skew = box("b", "f", {0.1, 0.1, 0.1}, 0.0, 0.0);
  skew.rotation(0, 1) = 0.5;
  EXPECT_THROW(SelfFilter({skew}), std::invalid_argument);
  EXPECT_THROW(SelfFilter({capsule("c", "f", {0, 0, 0}, {std::nan(""), 0, 0}, 0.1, 0.0)}), std::invalid_argument);
  const std::string why = sphere("upper_arm", "f", {0, 0, 0}, -1.0, 0.0).validate();
  EXPECT_NE(why.find("upper_arm"), std::string::npos) << why;
  EXPECT_NE(why.find("radius"), std::string::npos) << why;
  const SelfFilter f({sphere("s", "f", {0, 0, 0}, 0.1, 0.0)});
  EXPECT_THROW(f.filter({{0, 0, 0}}, {}), std::invalid_argument);
  SelfBodyShape shape;
  EXPECT_TRUE(selfBodyShapeFromString("capsule", &shape));
  EXPECT_EQ(shape, SelfBodyShape::kCapsule);
  EXPECT_FALSE(selfBodyShapeFromString("cylinder", &shape));
}
