// The SSOR sweeps in single precision, a vertex and its partner in one AVX register
// (PairedSweeps in fabric/sim/model.h; private to sim). A float's eight lanes hold two rows of
// the sweep, so one multiply-add does the work of two double ones (a probe of the 32² backward
// sweep's chain rows: 3.9-4.2 µs against 7.2-9.4 µs, on the 2-core EPYC VM; in the solver, with
// the separator's rows and the float copies, an iteration costs about two thirds of a double
// one). Only the sweeps and the PCG's recurrences are single; the right-hand side, the start's
// residual and the solution dv are double.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "fabric/sim/model.h"
#include "fabric/sim/state.h"

namespace fabric::sim::internal {

// Whether the solver options ask for the paired sweeps (one thread, SSOR, a tolerance of at
// least kSinglePrecisionTolerance, the option on, an even vertex count, a build with AVX2 and
// FMA). Whether the mesh allows them is MakePairedSweeps's answer.
bool WantsPairedSweeps(const Model& model) noexcept;

// The paired layout of model.split's sweep streams; false (and `paired` disabled) unless every
// row of the split's chains has the neighbours of its partner turned half a turn, slot for slot.
bool MakePairedSweeps(const Model& model, PairedSweeps& paired);

// P_i and G_i of this step as floats, paired (after BuildSsor, which writes the sweep blocks'
// floats as it makes them: PairedSweeps::float_dest)
void FillPairedBlocks(const Model& model, State& state) noexcept;

// The SSOR PCG's iterations from the start SolvePcgSsor made: r (packed, double) the start's
// filtered residual, b0 the zero guess's; dv grows by the solution's change. `stats` comes with
// plane and poor_start set; returns it completed.
SolveStats PairedIterations(const Model& model, State& state, const std::vector<Packed3>& r,
                            const Eigen::VectorXd& b0, Eigen::VectorXd& dv, SolveStats stats,
                            int max_iterations) noexcept;

}  // namespace fabric::sim::internal
