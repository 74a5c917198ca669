// Triangle meshes of the cloth in its rest shape: regular grids and OBJ files.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Dense>  // cross products are used on mesh data

#include "fabric/common/result.h"

namespace fabric::sim {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> positions;  // rest positions, m          (nv)
  std::vector<std::array<int, 3>> triangles;  // vertex indices, CCW      (nt)
  Eigen::Vector3d warp = Eigen::Vector3d::UnitX();  // material axis 1, projected on each triangle
  // Grid meshes remember their vertex counts so edges can be named; 0 for other meshes.
  int grid_nx = 0;
  int grid_ny = 0;
};

// A size[0] x size[1] metre rectangle in the z = 0 plane, one corner at the origin, x along the
// warp, with nx x ny vertices; vertex (i, j) has index i + nx * j. Cells are split along
// diagonals that alternate from row to row, so neither diagonal is favoured: mirroring the
// grid gives the same triangulation shifted by one row.
Result<TriangleMesh> MakeGrid(double size_x, double size_y, int nx, int ny);

// Reads vertices ("v") and faces ("f", polygons are fanned into triangles) from a Wavefront
// OBJ file. Texture and normal indices are ignored.
Result<TriangleMesh> LoadObj(const std::string& path, const Eigen::Vector3d& warp);
Result<TriangleMesh> ParseObj(const std::string& text, const Eigen::Vector3d& warp);

// Rejects meshes a solver cannot use, with a message naming the first offence: no triangles,
// out-of-range or repeated indices, non-finite coordinates, degenerate (near-zero area or
// sliver: quality 4 sqrt(3) A / (a² + b² + c²) below 1e-3, see mesh.cc) triangles, duplicate vertices, unused vertices, non-manifold edges (more than two
// triangles), inconsistent orientation, and a warp direction parallel to a triangle normal.
Status ValidateMesh(const TriangleMesh& mesh);

// The largest difference of two vertex indices within a triangle: how far apart in memory the
// solver's rows reach (33 for a 32 x 32 grid numbered row by row, near nv when numbered at
// random).
int Bandwidth(const TriangleMesh& mesh);

// The vertices in rows along the warp, the numbering the solver is fastest on (its sweeps, its
// single-precision pairs and its two-thread split are built on a grid's row-by-row order): the
// rest positions are sorted across the warp in the mesh's plane (the plane facing the side its
// triangles turn anticlockwise about), cut into rows half a typical edge wide, and each row is
// sorted along the warp. It depends on the geometry alone: MakeGrid's grid, its vertices
// numbered in any order, comes back as MakeGrid numbers it. Returns order[new index] = old index.
std::vector<int> RowOrder(const TriangleMesh& mesh);
// The mesh with vertex order[k] as its vertex k (the triangles keep their order and orientation)
TriangleMesh Renumbered(const TriangleMesh& mesh, const std::vector<int>& order);
// The mesh as Wavefront OBJ text, the coordinates to 17 digits (ParseObj reads it back exactly)
std::string ToObj(const TriangleMesh& mesh);

enum class GridEdge { kXMinus, kXPlus, kYMinus, kYPlus };
Result<GridEdge> GridEdgeFromString(const std::string& name);  // "x-", "x+", "y-", "y+"
const char* ToString(GridEdge edge);
// The vertex indices along one edge of a grid mesh (empty for a non-grid mesh).
std::vector<int> GridEdgeVertices(const TriangleMesh& mesh, GridEdge edge);

}  // namespace fabric::sim
