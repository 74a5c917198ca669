// Small reproductions of fabric-bench stability cells (bench/mode_stability.cc) for the sim
// tests, and the harness's energy measure: E(t) - E(0) - W_fingers(t) in units of m |g| L.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "fabric/sim/contact.h"
#include "test_scenes.h"

namespace fabric::sim::testing {

inline constexpr int kCellN = 16;  // 16² vertices on 20 x 20 cm

inline Material StabilityMaterial(double k, double b, double rho) {
  Material m;
  m.density = rho;
  m.stretch = {k, 0.8 * k, 0.08 * k, 0.3};
  m.bend = BendingRigidity{b, 0.8 * b};
  m.damping = {0.002, 0.01};
  return m;
}

// vertex (7, 7), near the centre
inline Eigen::Vector3d Vertex77() { return {7 * 0.2 / (kCellN - 1), 7 * 0.2 / (kCellN - 1), 0.0}; }

inline FingerSpec CellFinger(double mu_s, double mu_k) {
  FingerSpec f;
  f.name = "index";
  f.radius = 0.008;
  f.friction_static = mu_s;
  f.friction_kinetic = mu_k;
  return f;
}

// the base cell: x- and y- edges pinned, gravity, a fingertip rising from below into vertex
// (7, 7) until its top is 5 mm above the plane (0.2 s)
inline SceneSpec BaseCell(double k, double b, double rho, double dt) {
  SceneSpec spec = GridScene(0.2, 0.2, kCellN, kCellN, StabilityMaterial(k, b, rho));
  PinEdges(spec, {GridEdge::kXMinus, GridEdge::kYMinus});
  spec.dt = dt;
  spec.solver.tolerance = 1e-4;
  spec.solver.max_iterations = 100;
  FingerSpec f = CellFinger(0.4, 0.3);
  f.path = {{0.0, Vertex77() + Eigen::Vector3d(0, 0, -0.010)}, {0.2, Vertex77() + Eigen::Vector3d(0, 0, -0.003)}};
  spec.fingers = {f};
  return spec;
}

// the finger-speed cell: four edges pinned, a fingertip (friction 0.5) pressed 5 mm from above
// at x = 6 cm, then swept along the vertex row j = 7 at `speed` towards x = 14 cm
inline SceneSpec SweepCell(double k, double speed, double dt) {
  SceneSpec spec = GridScene(0.2, 0.2, kCellN, kCellN, StabilityMaterial(k, 1.5e-5, 0.2));
  PinEdges(spec, {GridEdge::kXMinus, GridEdge::kXPlus, GridEdge::kYMinus, GridEdge::kYPlus});
  spec.dt = dt;
  spec.solver.tolerance = 1e-4;
  spec.solver.max_iterations = 100;
  FingerSpec f = CellFinger(0.5, 0.5);
  const double z = 0.008 - 0.005, y = Vertex77().y();
  f.path = {{0.0, {0.06, y, 0.009}}, {0.02, {0.06, y, z}}, {0.02 + 0.08 / speed, {0.14, y, z}}};
  spec.fingers = {f};
  return spec;
}

// the base cell (k 500 N/m) with column 7 moved to `gap` from column 8 (slivers), and with
// `row_too` row 7 as well
inline SceneSpec SliverCell(double gap, bool row_too, int max_iterations) {
  SceneSpec spec = BaseCell(500, 1.5e-5, 0.2, 1e-3);
  spec.solver.max_iterations = max_iterations;
  const int c = 7, n = kCellN;
  const std::vector<Eigen::Vector3d> p = spec.mesh.positions;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      if (i == c) spec.mesh.positions[i + n * j].x() = p[c + 1 + n * j].x() - gap;
      if (row_too && j == c) spec.mesh.positions[i + n * j].y() = p[i + n * (c + 1)].y() - gap;
    }
  }
  return spec;
}

struct CellRun {
  double max_growth = 0.0;  // max over steps of (E - E0 - W_fingers) / (m |g| L)
  double max_finger_force = 0.0;  // N
  std::array<long, 6> statuses{};  // by StepStatus
  bool finite = true;
};

// Steps a cell as the stability harness does (fingers from their paths, the fingers' work from
// the force they feel and their velocity).
inline CellRun RunCellSteps(const Model& m, State& s, long steps) {
  Eigen::Vector3d lo = m.rest_positions.front(), hi = lo;
  for (const Eigen::Vector3d& p : m.rest_positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double scale = m.total_mass() * std::max(m.gravity.norm(), 1.0) * (hi - lo).norm();
  const double e0 = ComputeEnergies(m, s).total();
  double work = 0.0;
  CellRun r;
  for (long k = 0; k < steps; ++k) {
    SetFingersFromPaths(m, s);
    const StepStatus status = Step(m, s);
    ++r.statuses[static_cast<size_t>(status)];
    if (!Rejected(status)) {
      for (const FingerState& f : s.fingers) work -= f.force.dot(f.velocity) * m.dt;
    }
    for (const FingerState& f : s.fingers) r.max_finger_force = std::max(r.max_finger_force, f.force.norm());
    r.finite = r.finite && s.x.allFinite() && s.v.allFinite();
    const double growth = (ComputeEnergies(m, s).total() - e0 - work) / scale;
    r.max_growth = std::max(r.max_growth, std::isfinite(growth) ? growth : 1e300);
  }
  return r;
}

}  // namespace fabric::sim::testing
