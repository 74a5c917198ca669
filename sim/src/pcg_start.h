// The SSOR PCG's start (private to sim): the best point, in the energy norm, of the plane of
// the last step's change and the warm start (pcg_ssor.cc calls it between its first pass over
// A's rows, which also makes Â d, and its first sweeps).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "fabric/sim/model.h"
#include "fabric/sim/state.h"

namespace fabric::sim::internal {

// The start in span{y1, d} (y1 = S dv_last, the last step's change, and d = S dv_warm - y1, the
// warm start's extrapolation), with the coefficients c that minimise the energy norm of the
// error, ½ y'Ây - y'b', over that plane (a Galerkin projection, the warm start itself being
// c = (1, 1)): the predictor's direction scaled where the motion turned or stopped (after a
// contact changed, its extrapolation can be worse than none). Needs Â y1 and Â d: with
// Â (y1 + d) = b' - r (r the warm start's residual), only Â d is a product of its own.
struct StartPlane {
  double c1 = 1.0, c2 = 1.0;
};

// The coefficients, from dv = S dv_warm + q (y1 = dv - q - d), Â d, b' (b0) and r (packed);
// false (keep the warm start) where the plane's 2 x 2 Gram matrix is singular or not finite
// (d = 0, y1 = 0 after a rejected step, or d parallel to y1)
bool BestInPlane(const Model& model, const State& state, const Eigen::VectorXd& dv, const Eigen::VectorXd& q,
                 const Eigen::VectorXd& d, const Eigen::VectorXd& ad, const Eigen::VectorXd& b0,
                 const std::vector<Packed3>& r, StartPlane& plane) noexcept;

// True when the warm start's residual r (packed) is longer than a tenth of the zero guess's,
// b0 (unpreconditioned): the extrapolation then missed much of this step's change, and the next
// step starts from the plane (Step)
bool PoorStart(const Model& model, const State& state, const std::vector<Packed3>& r,
               const Eigen::VectorXd& b0) noexcept;

// dv = q + c1 y1 + c2 d and its residual r = b' - c1 Â y1 - c2 Â d = (1 - c1) b' + c1 r + (c1 - c2) Â d
void MoveToPlane(const Model& model, const State& state, const StartPlane& c, Eigen::VectorXd& dv,
                 const Eigen::VectorXd& q, const Eigen::VectorXd& d, const Eigen::VectorXd& ad,
                 const Eigen::VectorXd& b0, std::vector<Packed3>& r) noexcept;

}  // namespace fabric::sim::internal
