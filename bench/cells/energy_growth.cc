#include "energy_growth.h"

#include <algorithm>

#include "fabric/sim/energy.h"

namespace fabric::bench {
namespace {

double EnergyScale(const sim::Model& m) {
  Eigen::Vector3d lo = m.rest_positions.front(), hi = lo;
  for (const Eigen::Vector3d& p : m.rest_positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double g = std::max(m.gravity.norm(), 1.0);  // a weightless scene still gets a scale
  return std::max(m.total_mass() * g * (hi - lo).norm(), 1e-12);
}

}  // namespace

EnergyGrowth::EnergyGrowth(const sim::Model& model, const sim::State& start)
    : model_(model), scale_(EnergyScale(model)), e0_(sim::ComputeEnergies(model, start).total()) {}

double EnergyGrowth::AfterStep(const sim::State& state, bool rejected) {
  // the force the cloth exerts on a finger is f; the finger does -f·v dt on the cloth
  if (!rejected) {
    for (const sim::FingerState& f : state.fingers) work_in_ -= f.force.dot(f.velocity) * model_.dt;
  }
  return (sim::ComputeEnergies(model_, state).total() - e0_ - work_in_) / scale_;
}

}  // namespace fabric::bench
