#include "pcg_start.h"

#include <cmath>

#include "packed.h"
#include "parallel.h"

namespace fabric::sim::internal {
namespace {

// A Gram determinant below this fraction of its diagonal's product means the two directions
// are (nearly) parallel, and the plane is no plane
constexpr double kPlaneConditioning = 1e-10;

// A start whose residual is longer than this fraction of the zero guess's is poor (PoorStart),
// and the next step starts from the plane. Measured on the stability matrix of fabric-bench
// stability (91 cells): with the plane only after hard steps the stiff cells' steps at the
// iteration cap rose from 77 (the plane in every step) to 144; with the plane after a poor start
// too, 86 (and the figure-8 scene at 32² takes the plane in 21 % of its steps).
constexpr double kPoorStart = 0.1;

}  // namespace

bool BestInPlane(const Model& model, const State& state, const Eigen::VectorXd& dv, const Eigen::VectorXd& q,
                 const Eigen::VectorXd& d, const Eigen::VectorXd& ad, const Eigen::VectorXd& b0,
                 const std::vector<Packed3>& r, StartPlane& plane) noexcept {
  struct Dots {
    double a11 = 0, a12 = 0, a22 = 0, f1 = 0, f2 = 0;
  };
  Dots part[2];
  ParallelFor(state, model.num_vertices, [&](int begin, int end, int k) {
    V4 a11 = {}, a12 = {}, a22 = {}, f1 = {}, f2 = {};
    for (int i = begin; i < end; ++i) {
      const V4 di = Load3(d.data() + 3 * i), adi = Load3(ad.data() + 3 * i), bi = Load3(b0.data() + 3 * i);
      const V4 y1 = (Load3(dv.data() + 3 * i) - Load3(q.data() + 3 * i)) - di;
      const V4 ay1 = (bi - Load(r[i])) - adi;
      a11 = MultiplyAdd(y1, ay1, a11);
      a12 = MultiplyAdd(y1, adi, a12);
      a22 = MultiplyAdd(di, adi, a22);
      f1 = MultiplyAdd(y1, bi, f1);
      f2 = MultiplyAdd(di, bi, f2);
    }
    part[k] = {Sum(a11), Sum(a12), Sum(a22), Sum(f1), Sum(f2)};
  });
  const Dots g{part[0].a11 + part[1].a11, part[0].a12 + part[1].a12, part[0].a22 + part[1].a22,
               part[0].f1 + part[1].f1, part[0].f2 + part[1].f2};
  const double det = g.a11 * g.a22 - g.a12 * g.a12;
  if (!(g.a11 > 0.0) || !(g.a22 > 0.0) || !(det > kPlaneConditioning * g.a11 * g.a22)) return false;
  plane.c1 = (g.f1 * g.a22 - g.f2 * g.a12) / det;
  plane.c2 = (g.a11 * g.f2 - g.a12 * g.f1) / det;
  return std::isfinite(plane.c1) && std::isfinite(plane.c2);
}

bool PoorStart(const Model& model, const State& state, const std::vector<Packed3>& r,
               const Eigen::VectorXd& b0) noexcept {
  constexpr double kPoor2 = kPoorStart * kPoorStart;
  const double excess = ParallelSum(state, model.num_vertices, [&](int begin, int end) {
    V4 sum = {};
    for (int i = begin; i < end; ++i) {
      const V4 ri = Load(r[i]), bi = Load3(b0.data() + 3 * i);
      sum += ri * ri - kPoor2 * (bi * bi);
    }
    return Sum(sum);
  });
  return excess > 0.0;
}

void MoveToPlane(const Model& model, const State& state, const StartPlane& c, Eigen::VectorXd& dv,
                 const Eigen::VectorXd& q, const Eigen::VectorXd& d, const Eigen::VectorXd& ad,
                 const Eigen::VectorXd& b0, std::vector<Packed3>& r) noexcept {
  ParallelFor(state, model.num_vertices, [&](int begin, int end, int) {
    for (int i = begin; i < end; ++i) {
      const V4 di = Load3(d.data() + 3 * i), qi = Load3(q.data() + 3 * i);
      const V4 y1 = (Load3(dv.data() + 3 * i) - qi) - di;
      Store3(dv.data() + 3 * i, qi + (c.c1 * y1 + c.c2 * di));
      Store(r[i], (1.0 - c.c1) * Load3(b0.data() + 3 * i) + c.c1 * Load(r[i]) +
                      (c.c1 - c.c2) * Load3(ad.data() + 3 * i));
    }
  });
}

}  // namespace fabric::sim::internal
