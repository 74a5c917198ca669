#include "scenes.h"

#include <algorithm>
#include <cmath>

namespace fabric::bench {
namespace {

sim::SceneSpec Grid(double sx, double sy, int nx, int ny, const sim::Material& material) {
  sim::SceneSpec spec;
  auto grid = sim::MakeGrid(sx, sy, nx, ny);
  if (grid) spec.mesh = std::move(grid.value());  // a bad size shows up in Build()
  spec.material = material;
  return spec;
}

void Solver(sim::SceneSpec& spec, double tolerance, int max_iterations) {
  spec.solver.tolerance = tolerance;
  spec.solver.max_iterations = max_iterations;
}

}  // namespace

sim::Material PaperMaterial(bool bending, bool damping) {
  sim::Material m;
  m.density = 0.2;
  m.stretch = {500.0, 400.0, 40.0, 0.3};
  if (bending) m.bend = sim::BendingRigidity{1.5e-5, 1.2e-5};
  if (damping) m.damping = {0.002, bending ? 0.002 : 0.0};
  return m;
}

sim::SceneSpec PaperCloth(const ClothOptions& o) {
  sim::SceneSpec spec = Grid(0.2, 0.2, o.n, o.n, PaperMaterial(o.bending, o.damping));
  sim::PinGridEdges(spec, {sim::GridEdge::kXMinus, sim::GridEdge::kYMinus});
  spec.dt = o.dt;
  Solver(spec, o.tolerance, o.max_iterations);
  if (o.finger) {
    sim::FingerSpec f;
    f.name = "index";
    f.radius = 0.008;
    f.friction_static = 0.4;
    f.friction_kinetic = 0.3;
    f.path = {{0.0, Eigen::Vector3d(0.06, 0.06, 0.02)},
              {0.5, Eigen::Vector3d(0.06, 0.06, -0.01)},
              {1.5, Eigen::Vector3d(0.14, 0.06, -0.01)},
              {2.0, Eigen::Vector3d(0.14, 0.06, 0.02)}};
    spec.fingers = {f};
  }
  return spec;
}

sim::SceneSpec HangScene(int n, double tolerance) {
  sim::SceneSpec spec = Grid(0.2, 0.2, n, n, PaperMaterial(true, false));
  sim::PinGridEdges(spec, {sim::GridEdge::kYPlus});
  spec.gravity = Eigen::Vector3d(0.0, -9.81, 0.0);
  spec.dt = 1e-3;
  Solver(spec, tolerance, 100);
  return spec;
}

sim::SceneSpec CatenaryStrip(int nx, int ny, double dt, double tolerance) {
  sim::Material m;
  m.density = 0.2;
  m.stretch = {500.0, 400.0, 40.0, 0.0};
  m.damping.stretch = 0.01;
  sim::SceneSpec spec = Grid(0.20, 0.05, nx, ny, m);
  sim::PinGridEdges(spec, {sim::GridEdge::kXMinus, sim::GridEdge::kXPlus});
  spec.dt = dt;
  Solver(spec, tolerance, 2000);
  return spec;
}

sim::SceneSpec Cantilever(int nx, double rigidity, double dt, double tolerance) {
  sim::Material m;
  m.density = 0.2;
  m.stretch = {500.0, 400.0, 40.0, 0.0};
  m.bend = sim::BendingRigidity{rigidity, 0.8 * rigidity};
  m.damping.bend = 0.05;
  sim::SceneSpec spec = Grid(0.041, 0.01, nx, 3, m);
  for (int j = 0; j < 3; ++j) {
    spec.pinned.push_back(nx * j);
    spec.pinned.push_back(1 + nx * j);
  }
  std::sort(spec.pinned.begin(), spec.pinned.end());
  spec.dt = dt;
  Solver(spec, tolerance, 2000);
  return spec;
}

sim::SceneSpec PressedCloth(int n, double depth, double dt, double tolerance) {
  sim::SceneSpec spec = Grid(0.2, 0.2, n, n, PaperMaterial(true, false));
  spec.material.damping.stretch = 0.01;
  sim::PinGridEdges(spec, {sim::GridEdge::kXMinus, sim::GridEdge::kXPlus, sim::GridEdge::kYMinus, sim::GridEdge::kYPlus});
  spec.dt = dt;
  Solver(spec, tolerance, 3000);
  sim::FingerSpec f;
  f.name = "index";
  f.radius = 0.008;
  f.path = {{0.0, Eigen::Vector3d(0.1, 0.1, 0.012)}, {0.1, Eigen::Vector3d(0.1, 0.1, 0.008 - depth)}};
  spec.fingers = {f};
  return spec;
}

namespace {
bool g_double_sweeps = false;  // the whole run's (main sets it once, from --double-sweeps)
}  // namespace

void SetDoubleSweeps(bool double_sweeps) { g_double_sweeps = double_sweeps; }

Result<sim::Model> Build(const sim::SceneSpec& spec) {
  std::string error;
  if (Status s = sim::ValidateMesh(spec.mesh); !s) return Error{"mesh: " + s.error()};
  if (!spec.IsValid(&error)) return Error{"scene: " + error};
  if (!g_double_sweeps) return sim::Compile(spec);
  sim::SceneSpec double_spec = spec;
  double_spec.solver.single_precision_sweeps = false;
  return sim::Compile(double_spec);
}

}  // namespace fabric::bench
