#include "energy_guard.h"

#include <algorithm>

#include "fabric/sim/membrane.h"
#include "membrane_lanes.h"
#include "system.h"

namespace fabric::sim::internal {
namespace {

// The membrane energy of triangle t at x with rotation R, by the kernel of the batched loops
double TriangleEnergy(const Model& model, int t, const Matrix32d& R, const Eigen::VectorXd& x) {
  const MembraneElement& e = model.elements[t];
  const CornerLanes c = OneCorners(x.segment<3>(3 * e.v[0]), x.segment<3>(3 * e.v[1]), x.segment<3>(3 * e.v[2]));
  return Energies(OneElement(e), OneRotation(R), c, model.elasticity)[0];
}

// the energies of lanes [0, count)
double SumOfLanes(V4 e, int count) {
  double sum = 0.0;
  for (int lane = 0; lane < count; ++lane) sum += e[lane];
  return sum;
}

// The energy guard's budget, as a fraction of m |g| L (m the cloth's mass, |g| at least 1 m/s²,
// L the rest diagonal; the stability harness's scale, whose limit is 2 %): the growth beyond
// the constraints' work tolerated in any window of steps. Calibration (fabric-bench stability
// cells, the examples, every test): ordinary steps lose energy, so the ledger stays at or below
// zero; the steps that grew it beyond 1e-3 m g L were the unstable cells (sliver meshes at the
// PCG cap: +1e-3 per step and rising; k = 1e6 N/m, dt 5 ms: +0.18 in one converged step, the
// linearisation of large rotations; the stiff sweep: +1700 in one step) and single steps of
// other stiff, 5 ms cells (k >= 1e5 N/m, or a 2 m/s sweep) that grew their kinetic and elastic
// energy by 10-70 % in one step.
constexpr double kBudgetFraction = 1e-3;

}  // namespace

double GuardBudget(const Model& model) noexcept {
  Eigen::Vector3d lo = model.rest_positions.front(), hi = lo;
  for (const Eigen::Vector3d& p : model.rest_positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return kBudgetFraction * model.total_mass() * std::max(model.gravity.norm(), 1.0) * (hi - lo).norm();
}

double KineticEnergy(const Model& model, const Eigen::VectorXd& v) noexcept {
  return KineticEnergy(model, v, 0, model.num_vertices);
}
double GravitationalEnergy(const Model& model, const Eigen::VectorXd& x) noexcept {
  return GravitationalEnergy(model, x, 0, model.num_vertices);
}
double BendingEnergy(const Model& model, const Eigen::VectorXd& x) noexcept {
  return BendingEnergy(model, x, 0, model.num_vertices);
}

// The sum over the vertex rows [begin, end) of term(i), a packed 3-vector: in the lanes of two
// registers, alternate vertices in each, since one running sum waited on its own additions (the
// kinetic and gravitational energies took about 2 % of the 32² step with one)
template <typename Term>
FABRIC_INLINE double SumOverVertices(int begin, int end, Term&& term) noexcept {
  V4 e0 = {}, e1 = {};
  int i = begin;
  for (; i + 1 < end; i += 2) {
    e0 += term(i);
    e1 += term(i + 1);
  }
  if (i < end) e0 += term(i);
  return Sum(e0 + e1);
}

double KineticEnergy(const Model& model, const Eigen::VectorXd& v, int begin, int end) noexcept {
  return 0.5 * SumOverVertices(begin, end, [&](int i) FABRIC_INLINE_LAMBDA {
           const V4 vi = Load3(v.data() + 3 * i);
           return model.mass[i] * (vi * vi);
         });
}

double GravitationalEnergy(const Model& model, const Eigen::VectorXd& x, int begin, int end) noexcept {
  const V4 g = Load3(model.gravity.data());
  return -SumOverVertices(begin, end, [&](int i) FABRIC_INLINE_LAMBDA {
    return model.mass[i] * (g * Load3(x.data() + 3 * i));
  });
}

double BendingEnergy(const Model& model, const Eigen::VectorXd& x, int begin, int end) noexcept {
  if (!model.components.bending) return 0.0;
  // K_b is symmetric and its rows list their columns in increasing order: the diagonal, plus
  // twice the part right of it
  const ScalarCsr& k = model.bending;
  double diagonal = 0.0, upper = 0.0;
  for (int i = begin; i < end; ++i) {
    const auto xi = x.segment<3>(3 * i);
    diagonal += k.diag[i] * xi.squaredNorm();
    Eigen::Vector3d kx = Eigen::Vector3d::Zero();
    for (int s = k.row_start[i + 1] - 1; s >= k.row_start[i] && k.col[s] > i; --s) {
      kx += k.value[s] * x.segment<3>(3 * k.col[s]);
    }
    upper += xi.dot(kx);
  }
  return 0.5 * diagonal + upper;
}

double BendingEnergyAndProduct(const Model& model, const Eigen::VectorXd& x, Eigen::VectorXd& product, int begin,
                               int end) noexcept {
  V4 energy = {};
  for (int i = begin; i < end; ++i) {
    const V4 kx = BendingRowPacked(model.bending, x.data(), i);
    Store3(product.data() + 3 * i, kx);
    energy = MultiplyAdd(Load3(x.data() + 3 * i), kx, energy);
  }
  return 0.5 * Sum(energy);
}

double MembraneEnergyWith(const Model& model, const std::vector<Eigen::Matrix<double, 3, 2>>& rotation,
                          const Eigen::VectorXd& x) noexcept {
  double e = 0.0;
  for (const TriangleLanes& b : model.split.lanes) {
    const V4 lanes = Energies(LoadElements(b), GatherRotations(b, rotation), GatherCorners(b, x.data()), model.elasticity);
    e += SumOfLanes(lanes, b.count);
  }
  return e;
}

double MembraneEnergyPolar(const Model& model, const Eigen::VectorXd& x,
                           const std::vector<Eigen::Matrix<double, 3, 2>>& fallback,
                           std::vector<Eigen::Matrix<double, 3, 2>>& rotation, double* stress, int begin,
                           int end) noexcept {
  double e = 0.0;
  // two batches at a time (the kernels' pair functions; an odd last batch pairs with itself and
  // its copy is dropped), the energies added batch by batch
  const Elasticity elasticity = ElasticityOf(model.elasticity);
  for (int k = begin; k < end; k += 2) {
    const int k1 = k + 1 < end ? k + 1 : k;
    const TriangleLanes* b[2] = {&model.split.lanes[k], &model.split.lanes[k1]};
    const ElementLanes el[2] = {LoadElements(*b[0]), LoadElements(*b[1])};
    const CornerLanes c[2] = {GatherCorners(*b[0], x.data()), GatherCorners(*b[1], x.data())};
    PolarLanes p[2];
    PolarPair(el, c, p);
    RotationLanes r[2];
    for (int m = 0; m < 2; ++m) {
      StoreRotations(*b[m], p[m], fallback, rotation);
      // the rotations just stored are p's unless a lane's triangle collapsed (and kept another)
      r[m] = AllHaveRotation(p[m], b[m]->count) ? p[m].r : GatherRotations(*b[m], rotation);
    }
    V4 energy[2];
    EnergiesAndStressPair(el, r, c, elasticity, energy,
                          {stress + k * kStressDoubles, stress + k1 * kStressDoubles});
    e += SumOfLanes(energy[0], b[0]->count);
    if (k1 > k) e += SumOfLanes(energy[1], b[1]->count);
  }
  return e;
}

double RefreshAroundContacts(const Model& model, State& state) noexcept {
  const long stamp = state.guard_stamp;
  const Eigen::VectorXd& g = state.guard_x;
  const Eigen::VectorXd& x = state.x;
  double delta = 0.0;
  for (int i : state.contact_vertices) {
    for (int s = model.vertex_triangle_start[i]; s < model.vertex_triangle_start[i + 1]; ++s) {
      const int t = model.vertex_triangles[s];
      if (state.triangle_stamp[t] == stamp) continue;
      state.triangle_stamp[t] = stamp;
      const MembraneElement& el = model.elements[t];
      delta -= TriangleEnergy(model, t, state.rotation[t], g);
      state.rotation[t] = PolarRotation(el, x.segment<3>(3 * el.v[0]), x.segment<3>(3 * el.v[1]),
                                        x.segment<3>(3 * el.v[2]), state.rotation[t]);
      delta += TriangleEnergy(model, t, state.rotation[t], x);
    }
  }
  if (model.components.bending) {
    // ½ (g + d)' K (g + d) - ½ g' K g = d' K g + ½ d' K d, d nonzero on the contact vertices
    // only. The rows of K x that d changes (those of K's column i, which is its row i: K is
    // symmetric) are computed again, each once, exactly as a product over the whole cloth
    // would: the forces are bit for bit those of a step without the guard.
    const ScalarCsr& k = model.bending;
    for (int i : state.contact_vertices) {
      const Eigen::Vector3d di = x.segment<3>(3 * i) - g.segment<3>(3 * i);
      if (di.isZero(0.0)) continue;
      Eigen::Vector3d kg = Eigen::Vector3d::Zero(), kd = Eigen::Vector3d::Zero();
      for (int s = k.row_start[i]; s < k.row_start[i + 1]; ++s) {
        const int j = k.col[s];
        kg += k.value[s] * g.segment<3>(3 * j);
        kd += k.value[s] * (x.segment<3>(3 * j) - g.segment<3>(3 * j));
        if (state.vertex_stamp[j] == stamp) continue;
        state.vertex_stamp[j] = stamp;
        Store3(state.guard_bending.data() + 3 * j, BendingRowPacked(k, x.data(), j));
      }
      delta += di.dot(kg) + 0.5 * di.dot(kd);
    }
  }
  return delta;
}

}  // namespace fabric::sim::internal
