#include <gtest/gtest.h>

#include "am_mapping/polyhedron.h"

using am_mapping::Polyhedron;

TEST(Polyhedron, BoxContainsAndNormalsAreUnit) {
  const Polyhedron box = Polyhedron::fromBox(Eigen::Vector3d(-1, -2, 0), Eigen::Vector3d(1, 2, 3));
  ASSERT_EQ(box.numFaces(), 6);
  for (int i = 0; i < box.numFaces(); ++i) EXPECT_NEAR(box.A.row(i).norm(), 1.0, 1e-12);
  EXPECT_TRUE(box.contains(Eigen::Vector3d(0, 0, 1.5)));
  EXPECT_TRUE(box.contains(Eigen::Vector3d(0.9, 0, 1.5), 0.05));
  EXPECT_FALSE(box.contains(Eigen::Vector3d(0.9, 0, 1.5), 0.2));
  EXPECT_NEAR(box.maxViolation(Eigen::Vector3d(1.5, 0, 1.5)), 0.5, 1e-12);
}

TEST(Polyhedron, AddHalfSpaceNormalises) {
  Polyhedron p;
  p.addHalfSpace(Eigen::Vector3d(0, 0, 2), 4);  // z <= 2
  EXPECT_NEAR(p.b(0), 2.0, 1e-12);
  EXPECT_NEAR(p.maxViolation(Eigen::Vector3d(0, 0, 3)), 1.0, 1e-12);
}

TEST(Polyhedron, VerticesAndFaceLoopsOfACutBox) {
  Polyhedron p = Polyhedron::fromBox(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1));
  EXPECT_EQ(p.vertices().size(), 8u);
  p.addHalfSpace(Eigen::Vector3d(1, 1, 1), 2.5);  // cuts off the (1,1,1) corner
  EXPECT_EQ(p.vertices().size(), 10u);
  const auto loops = p.faceLoops();
  EXPECT_EQ(loops.size(), 7u);
  for (const auto& loop : loops) {
    ASSERT_GE(loop.size(), 3u);
    for (const auto& v : loop) EXPECT_LE(p.maxViolation(v), 1e-9);
  }
}
