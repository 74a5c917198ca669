#include "fabric/sim/state.h"

#include "cholmod_solver.h"
#include "energy_guard.h"
#include "membrane_lanes.h"
#include "worker_pair.h"
#include "fabric/config.h"

namespace fabric::sim {

const char* ToString(StepStatus status) {
  switch (status) {
    case StepStatus::kOk: return "ok";
    case StepStatus::kNotConverged: return "not_converged";
    case StepStatus::kIndefinite: return "indefinite";
    case StepStatus::kNonFinite: return "non_finite";
    case StepStatus::kDiverged: return "diverged";
    case StepStatus::kEnergyGrowth: return "energy_growth";
  }
  return "?";
}

State::State() = default;
State::~State() = default;
State::State(State&&) noexcept = default;
State& State::operator=(State&&) noexcept = default;
State::State(const State&) = default;
State& State::operator=(const State&) = default;

State MakeState(const Model& model) {
  const int nv = model.num_vertices, n = 3 * nv;
  State s;
  s.x.resize(n);
  for (int i = 0; i < nv; ++i) s.x.segment<3>(3 * i) = model.rest_positions[i];
  s.v = Eigen::VectorXd::Zero(n);
  s.dv = Eigen::VectorXd::Zero(n);
  s.dv_before = Eigen::VectorXd::Zero(n);
  s.force = Eigen::VectorXd::Zero(n);
  s.impulse = Eigen::VectorXd::Zero(n);
  s.rhs = Eigen::VectorXd::Zero(n);
  s.reaction = Eigen::VectorXd::Zero(n);
  // the rest frame of each triangle is its material frame: R = [u v]
  s.rotation.resize(model.num_triangles);
  for (int t = 0; t < model.num_triangles; ++t) {
    const auto& e = model.elements[t];
    const Eigen::Vector3d x0 = model.rest_positions[e.v[0]];
    const Eigen::Vector3d x1 = model.rest_positions[e.v[1]];
    const Eigen::Vector3d x2 = model.rest_positions[e.v[2]];
    const Eigen::Vector3d n3 = (x1 - x0).cross(x2 - x0).normalized();
    // recover u from p1 (the coordinates of x1 - x0 in the frame)
    const Eigen::Vector3d d = x1 - x0;
    const Eigen::Vector3d d_perp = n3.cross(d);
    const Eigen::Vector3d u = (e.p1.x() * d - e.p1.y() * d_perp) / d.squaredNorm();
    s.rotation[t] << u, n3.cross(u);
  }
  s.stiffness_blocks.assign(model.pattern.num_stored, PackedBlock::Zero());
  s.filter.assign(nv, FilterKind::kFree);
  s.filter_p.assign(nv, Eigen::Vector3d::Zero());
  s.filter_q.assign(nv, Eigen::Vector3d::Zero());
  s.z = Eigen::VectorXd::Zero(n);
  if (model.solver.preconditioner != PreconditionerType::kSsor) {
    s.precond.assign(nv, Eigen::Matrix3d::Identity());
  } else {
    s.ssor_precond.assign(nv, PackedBlock::Zero());
    s.ssor_diag.assign(nv, PackedBlock::Zero());
    s.sweep_blocks.assign(model.split.forward.block_col.size(), PackedBlock::Zero());
    for (auto* v : {&s.ssor_r, &s.ssor_p, &s.ssor_u, &s.ssor_t}) v->assign(nv, Packed3::Zero());
    if (model.paired.enabled) {
      s.paired_blocks.assign(24 * model.paired.num_pair_blocks + 12 * model.paired.num_single_blocks, 0.0f);
      for (auto* v : {&s.paired_precond, &s.paired_diag}) v->assign(12 * nv, 0.0f);
      for (auto* v : {&s.paired_r, &s.paired_p, &s.paired_t, &s.paired_u, &s.paired_y, &s.paired_src, &s.paired_src2}) {
        v->assign(4 * nv, 0.0f);
      }
    }
  }
  s.pcg_r = Eigen::VectorXd::Zero(n);
  s.pcg_c = Eigen::VectorXd::Zero(n);
  s.pcg_q = Eigen::VectorXd::Zero(n);
  s.pcg_s = Eigen::VectorXd::Zero(n);
  if (model.components.fingers) {
    s.fingers.resize(model.fingers.size());
    for (size_t k = 0; k < model.fingers.size(); ++k) {
      s.fingers[k].contacts.reserve(nv);
      s.fingers[k].grip = model.fingers[k].grip;
    }
    s.contact.assign(nv, VertexContact{});
    s.contact_vertices.reserve(nv);
    s.friction = Eigen::VectorXd::Zero(n);
    SetFingersFromPaths(model, s);
  }
  // the energy guard's scratch (allocated whether or not the scene uses it: a State is cheap
  // next to its Model, and the guard can be switched on without a new State)
  s.guard.budget = internal::GuardBudget(model);
  s.guard_x = s.x;
  s.guard_bending = Eigen::VectorXd::Zero(n);
  s.trial_x = Eigen::VectorXd::Zero(n);
  s.trial_v = Eigen::VectorXd::Zero(n);
  s.trial_dv = Eigen::VectorXd::Zero(n);
  s.trial_rotation = s.rotation;
  s.guard_stress.assign(internal::kStressDoubles * model.split.lanes.size(), 0.0);
  s.trial_stress = s.guard_stress;
  s.triangle_stamp.assign(model.num_triangles, 0);
  s.vertex_stamp.assign(model.num_vertices, 0);
  if (model.solver.threads == 2) s.workers = std::make_shared<internal::WorkerPair>();
#if FABRIC_WITH_SUITESPARSE
  if (model.solver.linear_solver == LinearSolverType::kCholmod) {
    s.cholmod = std::make_shared<CholmodSolver>(model);
  }
#endif
  return s;
}

}  // namespace fabric::sim
