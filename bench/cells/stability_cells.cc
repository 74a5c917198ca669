#include "stability_cells.h"

#include <cstdio>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

namespace fabric::bench {
namespace {

using sim::GridEdge;

// vertex (7, 7) of the grid, near the centre: contact is per vertex, so a fingertip (8 mm)
// placed between vertices 13 mm apart would touch nothing
const Eigen::Vector3d kVertex77(7 * 0.2 / (kCellN - 1), 7 * 0.2 / (kCellN - 1), 0.0);

// what every cell shares: the grid with `edges` pinned, gravity -z, the PCG at `tol` and 100
// iterations, and a fingertip (8 mm, frictionless, no path yet)
sim::SceneSpec Cloth(const sim::Material& material, std::initializer_list<GridEdge> edges,
                     double dt, double tol) {
  sim::SceneSpec spec;
  auto grid = sim::MakeGrid(0.2, 0.2, kCellN, kCellN);
  if (grid) spec.mesh = std::move(grid.value());  // a bad size shows up when the scene is built
  spec.material = material;
  sim::PinGridEdges(spec, edges);
  spec.dt = dt;
  spec.solver.tolerance = tol;
  spec.solver.max_iterations = 100;
  sim::FingerSpec f;
  f.name = "index";
  f.radius = 0.008;
  spec.fingers = {f};
  return spec;
}

}  // namespace

sim::Material StabilityMaterial(double k, double b, double rho) {
  sim::Material m;
  m.density = rho;
  m.stretch = {k, 0.8 * k, 0.08 * k, 0.3};
  m.bend = sim::BendingRigidity{b, 0.8 * b};
  m.damping = {0.002, 0.01};
  return m;
}

sim::SceneSpec BaseCell(double k, double b, double rho, double dt, double tol) {
  sim::SceneSpec spec =
      Cloth(StabilityMaterial(k, b, rho), {GridEdge::kXMinus, GridEdge::kYMinus}, dt, tol);
  sim::FingerSpec& f = spec.fingers[0];
  f.friction_static = 0.4;
  f.friction_kinetic = 0.3;
  f.path = {{0.0, kVertex77 + Eigen::Vector3d(0, 0, -0.010)},
            {0.2, kVertex77 + Eigen::Vector3d(0, 0, -0.003)}};
  return spec;
}

// the fingertip's footprint in the cloth plane, 7.4 mm, always covers a vertex of the row
sim::SceneSpec SweepCell(double k, double speed, double dt, double duration, double tol) {
  sim::SceneSpec spec =
      Cloth(StabilityMaterial(k, 1.5e-5, 0.2),
            {GridEdge::kXMinus, GridEdge::kXPlus, GridEdge::kYMinus, GridEdge::kYPlus}, dt, tol);
  sim::FingerSpec& f = spec.fingers[0];
  f.friction_static = f.friction_kinetic = 0.5;
  const double z = 0.008 - 0.005, x0 = 0.06, x1 = 0.14, y = kVertex77.y();
  f.path = {{0.0, Eigen::Vector3d(x0, y, 0.009)}, {0.02, Eigen::Vector3d(x0, y, z)}};
  double t = 0.02;
  bool right = true;
  while (t < duration && speed > 0) {
    t += (x1 - x0) / speed;
    f.path.push_back({t, Eigen::Vector3d(right ? x1 : x0, y, z)});
    right = !right;
  }
  return spec;
}

sim::SceneSpec PinchCell(double grip, double speed, double dt, double tol) {
  sim::SceneSpec spec =
      Cloth(StabilityMaterial(500, 1.5e-5, 0.2),
            {GridEdge::kXMinus, GridEdge::kXPlus, GridEdge::kYMinus, GridEdge::kYPlus}, dt, tol);
  const double r = 0.008, overlap = 0.0005, pull = 0.03;
  sim::FingerSpec index = spec.fingers[0], thumb = spec.fingers[0];
  index.name = "index";
  thumb.name = "thumb";
  for (sim::FingerSpec* f : {&index, &thumb}) {
    const double sign = f == &index ? 1.0 : -1.0;
    f->friction_static = f->friction_kinetic = 0.5;
    f->grip = grip;
    const Eigen::Vector3d at = kVertex77 + Eigen::Vector3d(0, 0, sign * (r - overlap / 2));
    f->path = {{0.0, at}, {0.05, at}};
    if (speed > 0) f->path.push_back({0.05 + pull / speed, at + Eigen::Vector3d(pull, 0, 0)});
  }
  spec.fingers = {index, thumb};
  return spec;
}

sim::SceneSpec BadMeshCell(double gap, bool row_too, double tol, int max_iterations) {
  sim::SceneSpec spec = BaseCell(500, 1.5e-5, 0.2, 1e-3, tol);
  spec.solver.max_iterations = max_iterations;
  const int c = 7, n = kCellN;
  std::vector<Eigen::Vector3d> p = spec.mesh.positions;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      if (i == c) p[i + n * j].x() = spec.mesh.positions[c + 1 + n * j].x() - gap;
      if (row_too && j == c) p[i + n * j].y() = spec.mesh.positions[i + n * (c + 1)].y() - gap;
    }
  }
  std::string obj = "# fabric-bench bad mesh\n";
  char line[128];
  for (const Eigen::Vector3d& v : p) {
    std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", v.x(), v.y(), v.z());
    obj += line;
  }
  for (const auto& t : spec.mesh.triangles) {
    std::snprintf(line, sizeof line, "f %d %d %d\n", t[0] + 1, t[1] + 1, t[2] + 1);
    obj += line;
  }
  auto mesh = sim::ParseObj(obj, spec.mesh.warp);
  if (mesh) spec.mesh = std::move(mesh.value());  // same vertex order: the pins still apply
  return spec;
}

}  // namespace fabric::bench
