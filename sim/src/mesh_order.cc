// A mesh's vertices renumbered in rows along the warp (mesh.h: RowOrder), the numbering the
// solver is fastest on: its sweep order, its single-precision pairs and its two-thread split are
// built on a grid numbered row by row (docs/architecture-notes.md: a random numbering of the
// figure-8 cloth took its step about 1.4 times as long).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "fabric/sim/mesh.h"

namespace fabric::sim {

int Bandwidth(const TriangleMesh& mesh) {
  int width = 0;
  for (const auto& t : mesh.triangles) {
    width = std::max(width, *std::max_element(t.begin(), t.end()) - *std::min_element(t.begin(), t.end()));
  }
  return width;
}

std::vector<int> RowOrder(const TriangleMesh& mesh) {
  const int nv = static_cast<int>(mesh.positions.size());
  std::vector<int> order(nv);
  std::iota(order.begin(), order.end(), 0);
  if (nv < 3) return order;
  // the mesh's plane: its normal is the axis of least spread of the rest positions
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& p : mesh.positions) centre += p / nv;
  Eigen::Matrix3d spread = Eigen::Matrix3d::Zero();
  for (const auto& p : mesh.positions) spread += (p - centre) * (p - centre).transpose();
  Eigen::Vector3d normal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(spread).eigenvectors().col(0);
  // facing the side the triangles' corners turn anticlockwise about, so that the order depends
  // on the geometry alone (a grid in z = 0 numbered in any order comes back row by row, as
  // MakeGrid numbers it)
  Eigen::Vector3d facing = Eigen::Vector3d::Zero();
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.positions[t[0]];
    facing += (mesh.positions[t[1]] - a).cross(mesh.positions[t[2]] - a);
  }
  if (facing.dot(normal) < 0.0) normal = -normal;
  // along: the warp in that plane; across: the plane's other axis (the normal where the warp is
  // the normal, which ValidateMesh refuses anyway)
  Eigen::Vector3d along = mesh.warp - mesh.warp.dot(normal) * normal;
  if (!(along.norm() > 1e-12)) return order;
  along.normalize();
  const Eigen::Vector3d across = normal.cross(along);
  std::vector<double> u(nv), v(nv);
  for (int i = 0; i < nv; ++i) {
    u[i] = along.dot(mesh.positions[i] - centre);
    v[i] = across.dot(mesh.positions[i] - centre);
  }
  // a row is half the mesh's typical step across it wide: the median over the triangles' edges
  // of how far an edge goes across, among the edges that go across at all
  double extent = 0.0;
  for (double value : v) extent = std::max(extent, std::fabs(value));
  std::vector<double> steps;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const double d = std::fabs(v[t[k]] - v[t[(k + 1) % 3]]);
      if (d > 1e-9 * extent) steps.push_back(d);
    }
  }
  if (steps.empty()) return order;  // a line of vertices: keep it
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  const double row_width = 0.5 * steps[steps.size() / 2];
  // rows across, then each row along the warp (ties by the old index, so the order is stable)
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return v[a] < v[b]; });
  std::vector<int> row(nv);
  int current = 0;
  double row_start = v[order[0]];
  for (int k = 0; k < nv; ++k) {
    if (v[order[k]] - row_start > row_width) ++current, row_start = v[order[k]];
    row[order[k]] = current;
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return row[a] != row[b] ? row[a] < row[b] : u[a] < u[b];
  });
  return order;
}

TriangleMesh Renumbered(const TriangleMesh& mesh, const std::vector<int>& order) {
  const int nv = static_cast<int>(mesh.positions.size());
  std::vector<int> number(nv);
  for (int k = 0; k < nv; ++k) number[order[k]] = k;
  TriangleMesh out;
  out.warp = mesh.warp;
  out.positions.reserve(nv);
  for (int k = 0; k < nv; ++k) out.positions.push_back(mesh.positions[order[k]]);
  out.triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) out.triangles.push_back({number[t[0]], number[t[1]], number[t[2]]});
  return out;
}

std::string ToObj(const TriangleMesh& mesh) {
  std::ostringstream s;
  char line[96];
  for (const auto& p : mesh.positions) {
    // 17 significant digits: the file reads back to the same doubles
    std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", p.x(), p.y(), p.z());
    s << line;
  }
  for (const auto& t : mesh.triangles) s << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  return s.str();
}

}  // namespace fabric::sim
