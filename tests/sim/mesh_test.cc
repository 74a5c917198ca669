#include "fabric/sim/mesh.h"
#include "fabric/sim/scene.h"

#include <gtest/gtest.h>

#include "test_scenes.h"

namespace fabric::sim {
namespace {

TEST(MakeGrid, IndexesVerticesAlongXFirstWithCornerAtOrigin) {
  auto grid = MakeGrid(0.2, 0.1, 5, 3);
  ASSERT_TRUE(grid.ok());
  ASSERT_EQ(grid->positions.size(), 15u);
  EXPECT_EQ(grid->triangles.size(), 2u * 4 * 2);
  EXPECT_TRUE(grid->positions[0].isApprox(Eigen::Vector3d(0, 0, 0)));
  // vertex (i, j) = i + nx j
  EXPECT_TRUE(grid->positions[3 + 5 * 2].isApprox(Eigen::Vector3d(0.15, 0.1, 0)));
  EXPECT_TRUE(ValidateMesh(*grid).ok());
}

TEST(MakeGrid, AlternatesDiagonalsSoNeitherIsFavoured) {
  auto grid = MakeGrid(1.0, 1.0, 5, 5);
  ASSERT_TRUE(grid.ok());
  int rising = 0, falling = 0;  // diagonal edges along (+1, +1) and (+1, -1)
  for (const auto& t : grid->triangles) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d d = grid->positions[t[(k + 1) % 3]] - grid->positions[t[k]];
      if (std::abs(d.x()) > 1e-12 && std::abs(d.y()) > 1e-12) (d.x() * d.y() > 0 ? rising : falling)++;
    }
  }
  EXPECT_GT(rising, 0);
  EXPECT_EQ(rising, falling);
}

TEST(MakeGrid, RejectsAbsurdSizes) {
  EXPECT_FALSE(MakeGrid(-0.2, 0.2, 4, 4).ok());
  EXPECT_FALSE(MakeGrid(0.2, std::nan(""), 4, 4).ok());
  EXPECT_FALSE(MakeGrid(0.2, 0.2, 1, 4).ok());
}

TEST(GridEdges, NameTheFourSides) {
  auto grid = MakeGrid(1.0, 1.0, 4, 3);
  ASSERT_TRUE(grid.ok());
  EXPECT_EQ(GridEdgeVertices(*grid, GridEdge::kXMinus), (std::vector<int>{0, 4, 8}));
  EXPECT_EQ(GridEdgeVertices(*grid, GridEdge::kXPlus), (std::vector<int>{3, 7, 11}));
  EXPECT_EQ(GridEdgeVertices(*grid, GridEdge::kYMinus), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(GridEdgeVertices(*grid, GridEdge::kYPlus), (std::vector<int>{8, 9, 10, 11}));
  EXPECT_FALSE(GridEdgeFromString("z+").ok());
  EXPECT_EQ(*GridEdgeFromString("y-"), GridEdge::kYMinus);
}

TEST(GridEdges, PinningKeepsThePinsSortedAndPinsACornerOnce) {
  SceneSpec spec;
  spec.mesh = *MakeGrid(1.0, 1.0, 4, 3);
  spec.pinned = {5};
  PinGridEdges(spec, {GridEdge::kXPlus, GridEdge::kYMinus});
  EXPECT_EQ(spec.pinned, (std::vector<int>{0, 1, 2, 3, 5, 7, 11}));
  SceneSpec obj;  // not a grid: no edges, nothing pinned
  obj.mesh = *ParseObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", Eigen::Vector3d::UnitX());
  PinGridEdges(obj, {GridEdge::kXMinus});
  EXPECT_TRUE(obj.pinned.empty());
}

TEST(Obj, ParsesVerticesFacesPolygonsAndNegativeIndices) {
  const std::string text =
      "# a unit square as one quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\n"
      "f 1//1 2//1 3//1 4//1\n";
  auto mesh = ParseObj(text, Eigen::Vector3d::UnitX());
  ASSERT_TRUE(mesh.ok()) << mesh.error();
  EXPECT_EQ(mesh->positions.size(), 4u);
  ASSERT_EQ(mesh->triangles.size(), 2u);
  EXPECT_TRUE(ValidateMesh(*mesh).ok());
  auto negative = ParseObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n", Eigen::Vector3d::UnitX());
  ASSERT_TRUE(negative.ok());
  EXPECT_EQ(negative->triangles[0], (std::array<int, 3>{0, 1, 2}));
}

TEST(Obj, ReportsTheLineOfBadInput) {
  auto bad_vertex = ParseObj("v 0 0\n", Eigen::Vector3d::UnitX());
  ASSERT_FALSE(bad_vertex.ok());
  EXPECT_NE(bad_vertex.error().find("line 1"), std::string::npos);
  auto bad_index = ParseObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", Eigen::Vector3d::UnitX());
  ASSERT_FALSE(bad_index.ok());
  EXPECT_NE(bad_index.error().find("line 4"), std::string::npos);
  EXPECT_FALSE(ParseObj("v 0 0 0\nf 1 x 2\n", Eigen::Vector3d::UnitX()).ok());
  EXPECT_FALSE(LoadObj("/nonexistent/cloth.obj", Eigen::Vector3d::UnitX()).ok());
}

TriangleMesh Square() {
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

void ExpectRejected(const TriangleMesh& m, const std::string& fragment) {
  const Status s = ValidateMesh(m);
  ASSERT_FALSE(s.ok()) << "expected a rejection mentioning '" << fragment << "'";
  EXPECT_NE(s.error().find(fragment), std::string::npos) << s.error();
}

TEST(ValidateMesh, RejectsWhatASolverCannotUse) {
  TriangleMesh degenerate = Square();
  degenerate.positions.push_back({2, 0, 0});
  degenerate.triangles.push_back({1, 4, 2});
  degenerate.triangles[0] = {0, 1, 4};  // three collinear points
  ExpectRejected(degenerate, "degenerate");

  TriangleMesh duplicate = Square();
  duplicate.positions.push_back({1, 1, 0});
  duplicate.triangles.push_back({1, 4, 3});
  ExpectRejected(duplicate, "duplicate");

  TriangleMesh unused = Square();
  unused.positions.push_back({5, 5, 0});
  ExpectRejected(unused, "belongs to no triangle");

  TriangleMesh flipped = Square();
  flipped.triangles[1] = {0, 3, 2};  // shares edge 0-2 in the same direction as triangle 0
  ExpectRejected(flipped, "same direction");

  TriangleMesh nonmanifold = Square();
  nonmanifold.positions.push_back({0.5, 0.5, 1.0});
  nonmanifold.triangles.push_back({2, 0, 4});  // a third triangle on edge 0-2
  nonmanifold.triangles.push_back({0, 2, 4});
  ExpectRejected(nonmanifold, "same direction");

  TriangleMesh out_of_range = Square();
  out_of_range.triangles[0][2] = 7;
  ExpectRejected(out_of_range, "out of range");

  TriangleMesh nan = Square();
  nan.positions[1].x() = std::nan("");
  ExpectRejected(nan, "non-finite");

  TriangleMesh warp = Square();
  warp.warp = Eigen::Vector3d::UnitZ();
  ExpectRejected(warp, "warp");

  TriangleMesh empty;
  ExpectRejected(empty, "no triangles");
}

TEST(Masses, LumpUniformlyOnTheGridAndSumToTheWeight) {
  auto spec = testing::GridScene(0.3, 0.2, 7, 5, testing::ClothMaterial(false));
  const Model m = testing::CompileOrDie(spec);
  EXPECT_NEAR(m.total_mass(), 0.2 * 0.3 * 0.2, 1e-15);
  const double cell = (0.3 / 6) * (0.2 / 4);
  // interior vertices carry one cell's area
  EXPECT_NEAR(m.vertex_area[1 + 7 * 1], cell, 1e-15);
  EXPECT_NEAR(m.vertex_area[2 + 7 * 1], cell, 1e-15);
  EXPECT_NEAR(m.vertex_area[0], cell / 4, 1e-15);
}

}  // namespace
}  // namespace fabric::sim
