// RowOrder (fabric/sim/mesh.h): the numbering the solver is fastest on, from the geometry alone.
#include <algorithm>
#include <numeric>
#include <random>

#include <gtest/gtest.h>

#include "fabric/sim/mesh.h"
#include "fabric/sim/model.h"
#include "test_scenes.h"

namespace fabric::sim {
namespace {

// the mesh with its vertices numbered in a random order (order[new] = old)
TriangleMesh Shuffled(const TriangleMesh& mesh, unsigned seed) {
  std::vector<int> order(mesh.positions.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(seed));
  return Renumbered(mesh, order);
}

bool Identity(const std::vector<int>& order) {
  for (int k = 0; k < static_cast<int>(order.size()); ++k) {
    if (order[k] != k) return false;
  }
  return true;
}

void ExpectSameMesh(const TriangleMesh& a, const TriangleMesh& b) {
  ASSERT_EQ(a.positions.size(), b.positions.size());
  for (std::size_t i = 0; i < a.positions.size(); ++i) EXPECT_EQ(a.positions[i], b.positions[i]) << i;
  EXPECT_EQ(a.triangles, b.triangles);
}

TEST(RowOrder, KeepsAGridNumberedRowByRow) {
  const TriangleMesh grid = *MakeGrid(0.2, 0.1, 12, 7);
  EXPECT_TRUE(Identity(RowOrder(grid)));
  EXPECT_EQ(Bandwidth(grid), 13);  // a row and one
}

TEST(RowOrder, NumbersAShuffledGridRowByRowAgain) {
  const TriangleMesh grid = *MakeGrid(0.2, 0.2, 32, 32);
  const TriangleMesh shuffled = Shuffled(grid, 7);
  EXPECT_GT(Bandwidth(shuffled), 900);
  ExpectSameMesh(Renumbered(shuffled, RowOrder(shuffled)), grid);
  // and where the warp runs along y, the rows run along y
  TriangleMesh along_y = shuffled;
  along_y.warp = Eigen::Vector3d::UnitY();
  const TriangleMesh by_columns = Renumbered(along_y, RowOrder(along_y));
  EXPECT_EQ(Bandwidth(by_columns), 33);
  EXPECT_EQ(by_columns.positions[1].x(), by_columns.positions[0].x());  // one row, along y
  EXPECT_GT(by_columns.positions[1].y(), by_columns.positions[0].y());
}

TEST(RowOrder, DependsOnTheGeometryNotOnThePlacement) {
  // the grid turned and moved in space, warp with it, then shuffled: back in the grid's order
  TriangleMesh grid = *MakeGrid(0.3, 0.2, 15, 10);
  const Eigen::Matrix3d turn =
      (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()) * Eigen::AngleAxisd(-0.4, Eigen::Vector3d::UnitZ()))
          .toRotationMatrix();
  for (auto& p : grid.positions) p = turn * p + Eigen::Vector3d(1.0, -2.0, 0.5);
  grid.warp = turn * Eigen::Vector3d::UnitX();
  EXPECT_TRUE(Identity(RowOrder(grid)));
  const TriangleMesh shuffled = Shuffled(grid, 3);
  ExpectSameMesh(Renumbered(shuffled, RowOrder(shuffled)), grid);
}

TEST(RowOrder, NarrowsAnIrregularMesh) {
  // a 30 x 30 grid with every vertex moved by up to a third of a cell, then shuffled
  TriangleMesh grid = *MakeGrid(0.2, 0.2, 30, 30);
  std::mt19937 random(11);
  std::uniform_real_distribution<double> jitter(-0.2 / 29 / 3, 0.2 / 29 / 3);
  for (auto& p : grid.positions) p += Eigen::Vector3d(jitter(random), jitter(random), 0.0);
  ASSERT_TRUE(ValidateMesh(grid).ok());
  const TriangleMesh shuffled = Shuffled(grid, 5);
  const TriangleMesh ordered = Renumbered(shuffled, RowOrder(shuffled));
  EXPECT_TRUE(ValidateMesh(ordered).ok());
  EXPECT_GT(Bandwidth(shuffled), 800);
  EXPECT_LE(Bandwidth(ordered), 3 * 30);  // a few rows of 30
}

TEST(RowOrder, GivesTheSolverItsPairedSweepsBack) {
  SceneSpec spec = testing::PinnedDampedCloth(0.2, 32);
  spec.solver.tolerance = 1e-3;
  spec.mesh = Shuffled(spec.mesh, 9);
  spec.pinned.clear();  // (the pins name the grid's vertices; the sweeps do not need them)
  const Model shuffled = testing::CompileOrDie(spec);
  EXPECT_FALSE(shuffled.paired.enabled);
  spec.mesh = Renumbered(spec.mesh, RowOrder(spec.mesh));
  const Model ordered = testing::CompileOrDie(spec);
  EXPECT_TRUE(ordered.paired.enabled);
}

TEST(ToObj, ReadsBackToTheSameMesh) {
  TriangleMesh grid = *MakeGrid(0.2, 0.1, 9, 4);
  grid.positions[5].z() = 1.0 / 3.0;  // a coordinate without a short decimal form
  const auto back = ParseObj(ToObj(grid), grid.warp);
  ASSERT_TRUE(back.ok()) << back.error();
  ExpectSameMesh(*back, grid);
}

}  // namespace
}  // namespace fabric::sim
