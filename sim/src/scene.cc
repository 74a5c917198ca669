#include "fabric/sim/scene.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <sstream>

namespace fabric::sim {

const char* ToString(LinearSolverType type) {
  switch (type) {
    case LinearSolverType::kPcg: return "pcg";
    case LinearSolverType::kCholmod: return "cholmod";
  }
  return "?";
}

Result<LinearSolverType> LinearSolverFromString(const std::string& name) {
  if (name == "pcg") return LinearSolverType::kPcg;
  if (name == "cholmod") return LinearSolverType::kCholmod;
  return Error{"unknown linear solver '" + name + "' (expected pcg or cholmod)"};
}

const char* ToString(PreconditionerType type) {
  switch (type) {
    case PreconditionerType::kSsor: return "ssor";
    case PreconditionerType::kBlockJacobi: return "block_jacobi";
  }
  return "?";
}

Result<PreconditionerType> PreconditionerFromString(const std::string& name) {
  if (name == "ssor") return PreconditionerType::kSsor;
  if (name == "block_jacobi") return PreconditionerType::kBlockJacobi;
  return Error{"unknown preconditioner '" + name + "' (expected ssor or block_jacobi)"};
}

double DefaultSsorOmega(int vertices) noexcept {
  // (log2 of the grid side, best ω) measured on the figure-8 scene
  static constexpr double kMeasured[][2] = {{4.0, 1.2}, {5.0, 1.3}, {6.0, 1.6}, {7.0, 1.8}};
  constexpr int kLast = std::size(kMeasured) - 1;
  const double side = 0.5 * std::log2(std::max(vertices, 1));
  if (side <= kMeasured[0][0]) return kMeasured[0][1];
  for (int k = 1; k <= kLast; ++k) {
    if (side <= kMeasured[k][0]) {
      const double f = (side - kMeasured[k - 1][0]) / (kMeasured[k][0] - kMeasured[k - 1][0]);
      return kMeasured[k - 1][1] + f * (kMeasured[k][1] - kMeasured[k - 1][1]);
    }
  }
  return kMeasured[kLast][1];
}

bool SolverOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& msg) {
    if (error) *error = msg;
    return false;
  };
  if (!(std::isfinite(tolerance) && tolerance > 0.0 && tolerance < 1.0)) {
    return fail("solver.tolerance must lie between 0 and 1 (relative residual)");
  }
  if (!(std::isfinite(velocity_tolerance) && velocity_tolerance >= 0.0)) {
    return fail("solver.velocity_tolerance must be a finite non-negative speed (m/s)");
  }
  if (threads != 1 && threads != 2) return fail("solver.threads must be 1 or 2");
  if (!(std::isfinite(ssor_omega) && ssor_omega >= 0.0 && ssor_omega < 2.0)) {
    return fail("solver.ssor_omega must be 0 (chosen by the mesh's size) or lie strictly between 0 and 2");
  }
  if (max_iterations < 1 || max_iterations > 100000) {
    return fail("solver.max_iterations must be between 1 and 100000");
  }
  if (rescue_iterations < 0 || rescue_iterations > 100000) {
    return fail("solver.rescue_iterations must be between 0 and 100000");
  }
  return true;
}

bool SceneSpec::IsValid(std::string* error) const {
  auto fail = [&](const std::string& msg) {
    if (error) *error = msg;
    return false;
  };
  if (!material.IsValid(error)) return false;
  if (!solver.IsValid(error)) return false;
  if (!(std::isfinite(dt) && dt > 0.0 && dt <= 0.1)) {
    std::ostringstream s;
    s << "dt = " << dt << " s: the time step must be positive and at most 0.1 s";
    return fail(s.str());
  }
  if (!gravity.allFinite() || gravity.norm() > 1000.0) {
    return fail("gravity must be a finite vector of at most 1000 m/s^2");
  }
  if (fingers.size() > 2) return fail("fingers: at most two fingertips (index and thumb)");
  for (const FingerSpec& f : fingers) {
    if (!f.IsValid(error)) return false;
  }
  if (fingers.size() == 2 && fingers[0].name == fingers[1].name) {
    return fail("fingers: two fingertips named '" + fingers[0].name + "'");
  }
  const int nv = static_cast<int>(mesh.positions.size());
  for (size_t k = 0; k < pinned.size(); ++k) {
    if (pinned[k] < 0 || pinned[k] >= nv) {
      return fail("pin: vertex " + std::to_string(pinned[k]) + " does not exist (the mesh has " +
                  std::to_string(nv) + " vertices)");
    }
    if (k > 0 && pinned[k] <= pinned[k - 1]) return fail("pin: the vertex list must be sorted and unique");
  }
  return true;
}

void PinGridEdges(SceneSpec& spec, std::initializer_list<GridEdge> edges) {
  for (GridEdge e : edges) {
    for (int v : GridEdgeVertices(spec.mesh, e)) spec.pinned.push_back(v);
  }
  std::sort(spec.pinned.begin(), spec.pinned.end());
  spec.pinned.erase(std::unique(spec.pinned.begin(), spec.pinned.end()), spec.pinned.end());
}

}  // namespace fabric::sim
