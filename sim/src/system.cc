#include "system.h"

#include <cmath>

namespace fabric::sim::internal {

void AddMembraneProduct(const Model& model, const State& state, double scale,
                        const Eigen::VectorXd& x, Eigen::VectorXd& y) noexcept {
  const BlockPattern& p = model.pattern;
  for (int i = 0; i < model.num_vertices; ++i) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int s = p.row_start[i]; s < p.row_start[i + 1]; ++s) {
      sum.noalias() += state.stiffness_blocks[s] * x.segment<3>(3 * p.col[s]);
    }
    y.segment<3>(3 * i) += scale * sum;
  }
}

void AddBendingProduct(const Model& model, double scale, const Eigen::VectorXd& x,
                       Eigen::VectorXd& y) noexcept {
  const ScalarCsr& k = model.bending;
  for (int i = 0; i < model.num_vertices; ++i) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int s = k.row_start[i]; s < k.row_start[i + 1]; ++s) {
      sum += k.value[s] * x.segment<3>(3 * k.col[s]);
    }
    y.segment<3>(3 * i) += scale * sum;
  }
}

void MultiplySystem(const Model& model, const State& state, const Eigen::VectorXd& x,
                    Eigen::VectorXd& y) noexcept {
  for (int i = 0; i < model.num_vertices; ++i) {
    y.segment<3>(3 * i) = model.mass[i] * x.segment<3>(3 * i);
  }
  AddMembraneProduct(model, state, state.membrane_coeff, x, y);
  if (model.components.bending) AddBendingProduct(model, state.bending_coeff, x, y);
}

void ApplyFilter(const State& state, Eigen::VectorXd& x) noexcept {
  const int nv = static_cast<int>(state.filter.size());
  for (int i = 0; i < nv; ++i) {
    auto xi = x.segment<3>(3 * i);
    switch (state.filter[i]) {
      case FilterKind::kFree: break;
      case FilterKind::kOneAxis: xi -= state.filter_p[i].dot(xi) * state.filter_p[i]; break;
      case FilterKind::kTwoAxes:
        xi -= state.filter_p[i].dot(xi) * state.filter_p[i] + state.filter_q[i].dot(xi) * state.filter_q[i];
        break;
      case FilterKind::kFixed: xi.setZero(); break;
    }
  }
}

void ApplyComplementFilter(const State& state, Eigen::VectorXd& x) noexcept {
  const int nv = static_cast<int>(state.filter.size());
  for (int i = 0; i < nv; ++i) {
    auto xi = x.segment<3>(3 * i);
    switch (state.filter[i]) {
      case FilterKind::kFree: xi.setZero(); break;
      case FilterKind::kOneAxis: xi = state.filter_p[i].dot(xi) * state.filter_p[i]; break;
      case FilterKind::kTwoAxes:
        xi = state.filter_p[i].dot(xi) * state.filter_p[i] + state.filter_q[i].dot(xi) * state.filter_q[i];
        break;
      case FilterKind::kFixed: break;
    }
  }
}

bool BuildBlockJacobi(const Model& model, State& state) noexcept {
  bool ok = true;
  for (int i = 0; i < model.num_vertices; ++i) {
    Eigen::Matrix3d d = state.membrane_coeff * state.stiffness_blocks[model.pattern.diag[i]];
    d.diagonal().array() += model.mass[i];
    if (model.components.bending) d.diagonal().array() += state.bending_coeff * model.bending.diag[i];
    // the diagonal block of an SPD matrix is SPD: its determinant and leading minors are positive
    const double det = d.determinant();
    if (!(det > 0.0) || !(d(0, 0) > 0.0)) {
      ok = false;
      state.precond[i].setIdentity();
      continue;
    }
    state.precond[i] = d.inverse();
  }
  return ok;
}

SolveStats SolvePcg(const Model& model, State& state) noexcept {
  const int nv = model.num_vertices;
  Eigen::VectorXd& dv = state.dv;
  Eigen::VectorXd& r = state.pcg_r;
  Eigen::VectorXd& c = state.pcg_c;
  Eigen::VectorXd& q = state.pcg_q;
  Eigen::VectorXd& s = state.pcg_s;
  auto precondition = [&](const Eigen::VectorXd& in, Eigen::VectorXd& out) {
    for (int i = 0; i < nv; ++i) out.segment<3>(3 * i).noalias() = state.precond[i] * in.segment<3>(3 * i);
  };

  // the tolerance is relative to the residual of a zero guess, S (b - A (I - S) z), as in
  // Baraff & Witkin: a good warm start then needs few iterations instead of having to shrink
  // its own small residual by the same factor
  q = state.z;
  ApplyComplementFilter(state, q);
  if (q.squaredNorm() > 0.0) {
    MultiplySystem(model, state, q, s);
    r = state.rhs - s;
  } else {
    r = state.rhs;
  }
  ApplyFilter(state, r);
  precondition(r, c);
  const double delta0 = r.dot(c);

  // dv = S y0 + (I - S) z: keep the warm start in the free directions, prescribe z elsewhere
  ApplyFilter(state, dv);
  dv += q;

  // r = S (b - A dv);  c = S P r;  δ = r'c
  MultiplySystem(model, state, dv, q);
  r = state.rhs - q;
  ApplyFilter(state, r);
  precondition(r, c);
  ApplyFilter(state, c);
  double delta = r.dot(c);

  SolveStats stats;
  stats.initial_residual = std::sqrt(std::max(delta0, 0.0));
  if (!(delta >= 0.0) || !(delta0 >= 0.0)) {  // negative or NaN: A is not positive definite
    stats.indefinite = true;
    return stats;
  }
  const double tol2 = model.solver.tolerance * model.solver.tolerance;
  // the floor never goes below round-off: 1e-12 m/s over the cloth (with none, a state at
  // rest, whose b is round-off itself, made the PCG chase noise for thousands of iterations)
  const double v_floor = std::max(model.solver.velocity_tolerance, 1e-12);
  const double floor = model.total_mass() * v_floor * v_floor;
  const double stop = std::max(tol2 * delta0, floor);
  int k = 0;
  while (delta > stop && k < model.solver.max_iterations) {
    MultiplySystem(model, state, c, q);
    ApplyFilter(state, q);
    const double cq = c.dot(q);
    if (!(cq > 0.0)) {  // loss of positive definiteness (or NaN)
      stats.iterations = k;
      stats.final_residual = std::sqrt(std::max(delta, 0.0));
      stats.converged = false;
      stats.indefinite = true;
      return stats;
    }
    const double alpha = delta / cq;
    dv += alpha * c;
    r -= alpha * q;
    precondition(r, s);
    const double delta_old = delta;
    delta = r.dot(s);
    c = s + (delta / delta_old) * c;
    ApplyFilter(state, c);
    ++k;
  }
  stats.iterations = k;
  stats.final_residual = std::sqrt(std::max(delta, 0.0));
  stats.converged = delta <= stop;
  return stats;
}

}  // namespace fabric::sim::internal
