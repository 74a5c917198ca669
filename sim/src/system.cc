#include "system.h"

#include "parallel.h"

#include <cmath>

namespace fabric::sim::internal {

void AddMembraneProduct(const Model& model, const State& state, double scale,
                        const Eigen::VectorXd& x, Eigen::VectorXd& y) noexcept {
  for (int i = 0; i < model.num_vertices; ++i) y.segment<3>(3 * i) += scale * MembraneRow(model, state, x, i);
}

void AddBendingProduct(const Model& model, double scale, const Eigen::VectorXd& x,
                       Eigen::VectorXd& y) noexcept {
  AddBendingProduct(model, scale, x, y, 0, model.num_vertices);
}

void AddBendingProduct(const Model& model, double scale, const Eigen::VectorXd& x, Eigen::VectorXd& y,
                       int begin, int end) noexcept {
  const ScalarCsr& k = model.bending;
  for (int i = begin; i < end; ++i) {
    y.segment<3>(3 * i) += scale * BendingRow(k, x, i);
  }
}

void CompleteRhs(const Model& model, State& state) noexcept {
  const bool bending = model.components.bending;
  const Eigen::VectorXd& v = state.v;
  ParallelFor(state, model.num_vertices, [&](int begin, int end, int) {
    for (int i = begin; i < end; ++i) {
      Eigen::Vector3d b = state.impulse.segment<3>(3 * i) - state.membrane_coeff * MembraneRow(model, state, v, i);
      if (bending) b -= state.bending_coeff * BendingRow(model.bending, v, i);
      state.rhs.segment<3>(3 * i) = b;
    }
  });
}

void ComputeReactions(const Model& model, State& state) noexcept {
  const double inv_h = 1.0 / model.dt;
  state.reaction.setZero();
  ForEachConstrained(model, state, [&](int i) {
    const Eigen::Vector3d residual = SystemRow(model, state, state.dv, i) - state.rhs.segment<3>(3 * i);
    state.reaction.segment<3>(3 * i) = inv_h * (residual - Filtered(state, i, residual));
  });
}

void MultiplySystem(const Model& model, const State& state, const Eigen::VectorXd& x,
                    Eigen::VectorXd& y) noexcept {
  for (int i = 0; i < model.num_vertices; ++i) {
    y.segment<3>(3 * i) = model.mass[i] * x.segment<3>(3 * i);
  }
  AddMembraneProduct(model, state, state.membrane_coeff, x, y);
  if (model.components.bending) AddBendingProduct(model, state.bending_coeff, x, y);
}


void ApplyFilter(const Model& model, const State& state, Eigen::VectorXd& x) noexcept {
  ForEachConstrained(model, state, [&](int i) { x.segment<3>(3 * i) = Filtered(state, i, x.segment<3>(3 * i)); });
}

void PrescribedChange(const Model& model, const State& state, Eigen::VectorXd& q) noexcept {
  q.setZero();
  ForEachConstrained(model, state, [&](int i) {
    const Eigen::Vector3d zi = state.z.segment<3>(3 * i);
    q.segment<3>(3 * i) = zi - Filtered(state, i, zi);
  });
}

void ZeroGuessResidual(const Model& model, const State& state, const Eigen::VectorXd& q, Eigen::VectorXd& b) noexcept {
  b = state.rhs;
  const BlockPattern& p = model.pattern;
  const ScalarCsr& kb = model.bending;
  for (int j = 0; j < model.num_vertices; ++j) {
    if (state.filter[j] == FilterKind::kFree) continue;
    const Eigen::Vector3d qj = q.segment<3>(3 * j);
    if (qj.isZero(0.0)) continue;
    // column j of the symmetric A: A_ij is the stored block of (i, j) if i <= j, its
    // transpose if i > j
    b.segment<3>(3 * j) -= model.mass[j] * qj;
    for (int k = p.row_start[j]; k < p.row_start[j + 1]; ++k) {
      const int i = p.col[k];
      const auto stored = state.stiffness_blocks[p.block[k]].topRows<3>();
      b.segment<3>(3 * i) -= state.membrane_coeff * (i <= j ? Eigen::Vector3d(stored * qj) : Eigen::Vector3d(stored.transpose() * qj));
    }
    if (!model.components.bending) continue;
    for (int k = kb.row_start[j]; k < kb.row_start[j + 1]; ++k) {
      b.segment<3>(3 * kb.col[k]) -= (state.bending_coeff * kb.value[k]) * qj;
    }
  }
  ApplyFilter(model, state, b);
}

bool BuildBlockJacobi(const Model& model, State& state) noexcept {
  bool ok = true;
  for (int i = 0; i < model.num_vertices; ++i) {
    Eigen::Matrix3d d = state.membrane_coeff * MembraneDiagonal(model, state, i);
    d.diagonal().array() += DiagonalAdd(model, state, i);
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

SolveStats SolvePcgBlockJacobi(const Model& model, State& state, int max_iterations) noexcept {
  const int nv = model.num_vertices;
  Eigen::VectorXd& dv = state.dv;
  Eigen::VectorXd& r = state.pcg_r;
  Eigen::VectorXd& c = state.pcg_c;
  Eigen::VectorXd& q = state.pcg_q;
  Eigen::VectorXd& s = state.pcg_s;

  // the residual of a zero guess, S (b - A (I - S) z), the reference of the tolerance (StopThreshold)
  PrescribedChange(model, state, q);
  ZeroGuessResidual(model, state, q, s);
  // δ0 = b'' P b';  dv = S y0 + (I - S) z
  const double delta0 = ParallelSum(state, nv, [&](int begin, int end) {
    double d = 0.0;
    for (int i = begin; i < end; ++i) d += s.segment<3>(3 * i).dot(state.precond[i] * s.segment<3>(3 * i));
    return d;
  });
  ApplyFilter(model, state, dv);
  dv += q;

  // r = S (b - A dv);  c = S P r;  δ = r'c
  double delta = ParallelSum(state, nv, [&](int begin, int end) {
    double d = 0.0;
    for (int i = begin; i < end; ++i) {
      const Eigen::Vector3d ri = Filtered(state, i, state.rhs.segment<3>(3 * i) - SystemRow(model, state, dv, i));
      const Eigen::Vector3d ci = Filtered(state, i, state.precond[i] * ri);
      r.segment<3>(3 * i) = ri;
      c.segment<3>(3 * i) = ci;
      d += ri.dot(ci);
    }
    return d;
  });

  SolveStats stats;
  if (!StartedAt(stats, delta0, delta)) return stats;
  const double stop = StopThreshold(model, delta0);
  int k = 0;
  while (delta > stop && k < max_iterations) {
    // q = S A c;  c'q
    const double cq = ParallelSum(state, nv, [&](int begin, int end) {
      double d = 0.0;
      for (int i = begin; i < end; ++i) {
        const Eigen::Vector3d qi = Filtered(state, i, SystemRow(model, state, c, i));
        q.segment<3>(3 * i) = qi;
        d += c.segment<3>(3 * i).dot(qi);
      }
      return d;
    });
    if (!(cq > 0.0)) return EndedAt(stats, k, delta, stop, true);  // loss of positive definiteness (or NaN)
    const double alpha = delta / cq;
    // dv += α c;  r -= α q;  s = P r;  δ = r's
    const double delta_new = ParallelSum(state, nv, [&](int begin, int end) {
      double d = 0.0;
      for (int i = begin; i < end; ++i) {
        dv.segment<3>(3 * i) += alpha * c.segment<3>(3 * i);
        const Eigen::Vector3d ri = r.segment<3>(3 * i) - alpha * q.segment<3>(3 * i);
        const Eigen::Vector3d si = state.precond[i] * ri;
        r.segment<3>(3 * i) = ri;
        s.segment<3>(3 * i) = si;
        d += ri.dot(si);
      }
      return d;
    });
    const double beta = delta_new / delta;
    delta = delta_new;
    // c = S (s + β c)
    ParallelFor(state, nv, [&](int begin, int end, int) {
      for (int i = begin; i < end; ++i) {
        c.segment<3>(3 * i) = Filtered(state, i, s.segment<3>(3 * i) + beta * c.segment<3>(3 * i));
      }
    });
    ++k;
  }
  return EndedAt(stats, k, delta, stop, false);
}

}  // namespace fabric::sim::internal
