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

void Pin(sim::SceneSpec& spec, std::initializer_list<sim::GridEdge> edges) {
  for (sim::GridEdge e : edges) {
    for (int v : sim::GridEdgeVertices(spec.mesh, e)) spec.pinned.push_back(v);
  }
  std::sort(spec.pinned.begin(), spec.pinned.end());
  spec.pinned.erase(std::unique(spec.pinned.begin(), spec.pinned.end()), spec.pinned.end());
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
  Pin(spec, {sim::GridEdge::kXMinus, sim::GridEdge::kYMinus});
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
  Pin(spec, {sim::GridEdge::kYPlus});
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
  Pin(spec, {sim::GridEdge::kXMinus, sim::GridEdge::kXPlus});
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
  Pin(spec, {sim::GridEdge::kXMinus, sim::GridEdge::kXPlus, sim::GridEdge::kYMinus, sim::GridEdge::kYPlus});
  spec.dt = dt;
  Solver(spec, tolerance, 3000);
  sim::FingerSpec f;
  f.name = "index";
  f.radius = 0.008;
  f.path = {{0.0, Eigen::Vector3d(0.1, 0.1, 0.012)}, {0.1, Eigen::Vector3d(0.1, 0.1, 0.008 - depth)}};
  spec.fingers = {f};
  return spec;
}

Result<sim::Model> Build(const sim::SceneSpec& spec) {
  std::string error;
  if (Status s = sim::ValidateMesh(spec.mesh); !s) return Error{"mesh: " + s.error()};
  if (!spec.IsValid(&error)) return Error{"scene: " + error};
  return sim::Compile(spec);
}

Catenary Irvine(double l0, double ea, double w) {
  const double weight = w * l0;
  auto span = [&](double h) { return h * l0 / ea + 2.0 * h / w * std::asinh(weight / (2.0 * h)); };
  // span(H) grows from 0 to beyond l0 as H grows: bisection on log H
  double lo = 1e-12, hi = 1e6;
  for (int k = 0; k < 300; ++k) {
    const double mid = std::sqrt(lo * hi);
    (span(mid) < l0 ? lo : hi) = mid;
  }
  const double h = std::sqrt(lo * hi);
  const double r = weight / (2.0 * h);
  return {h, w * l0 * l0 / (8.0 * ea) + h / w * (std::sqrt(1.0 + r * r) - 1.0)};
}

namespace {

// RK4 of (θ, θ') from s = 0 with θ'(0) = m; returns the tip and θ'(l) in *end_slope
Tip Shoot(double b, double w, double l, double m, double* end_slope) {
  const int n = 4000;
  const double ds = l / n;
  double th = 0.0, om = m, x = 0.0, z = 0.0;
  auto f = [&](double s, double o, double t, double* dt, double* dom) {
    *dt = o;
    *dom = -w / b * (l - s) * std::cos(t);
  };
  for (int k = 0; k < n; ++k) {
    const double s = k * ds;
    double k1t, k1o, k2t, k2o, k3t, k3o, k4t, k4o;
    f(s, om, th, &k1t, &k1o);
    f(s + ds / 2, om + ds / 2 * k1o, th + ds / 2 * k1t, &k2t, &k2o);
    f(s + ds / 2, om + ds / 2 * k2o, th + ds / 2 * k2t, &k3t, &k3o);
    f(s + ds, om + ds * k3o, th + ds * k3t, &k4t, &k4o);
    const double th_next = th + ds / 6 * (k1t + 2 * k2t + 2 * k3t + k4t);
    x += ds / 2 * (std::cos(th) + std::cos(th_next));
    z -= ds / 2 * (std::sin(th) + std::sin(th_next));
    om += ds / 6 * (k1o + 2 * k2o + 2 * k3o + k4o);
    th = th_next;
  }
  *end_slope = om;
  return {x, z};
}

}  // namespace

Tip HeavyElastica(double rigidity, double weight_per_area, double length) {
  // θ'(l) grows with θ'(0): bisection between 0 and the small-deflection root moment
  double lo = 0.0, hi = weight_per_area * length * length / (2.0 * rigidity);
  double end = 0.0;
  for (int k = 0; k < 80; ++k) {
    const double mid = 0.5 * (lo + hi);
    Shoot(rigidity, weight_per_area, length, mid, &end);
    (end < 0.0 ? lo : hi) = mid;
  }
  return Shoot(rigidity, weight_per_area, length, 0.5 * (lo + hi), &end);
}

double ClampPosition(double length, int nx) { return 0.5 * length / (nx - 1); }

}  // namespace fabric::bench
