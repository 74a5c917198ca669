#include "report.h"

#include <algorithm>
#include <numeric>

#include "fabric/sim/energy.h"
#include "fabric/sim/version.h"

namespace fabric::tools {
namespace {

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

nlohmann::json BuildReport(const std::string& scene_path, const sim::Model& model,
                           const sim::State& state, const RunSummary& summary) {
  nlohmann::json r;
  r["fabric_sim_version"] = Version();
  r["scene"] = scene_path;
  r["vertices"] = model.num_vertices;
  r["triangles"] = model.num_triangles;
  r["components"] = model.components.Names();
  r["linear_solver"] = sim::ToString(model.solver.linear_solver);
  r["dt"] = model.dt;
  r["time"] = state.time;
  r["steps"] = summary.steps;
  r["reached_rest"] = summary.reached_rest;
  r["last_status"] = sim::ToString(state.last_status);
  r["rejected_steps"] = summary.rejected;
  r["energy_corrected_steps"] = summary.energy_corrected;

  nlohmann::json positions = nlohmann::json::array();
  for (int i = 0; i < model.num_vertices; ++i) positions.push_back(Vec(state.x.segment<3>(3 * i)));
  r["positions"] = std::move(positions);

  std::vector<double> iters(summary.iterations.begin(), summary.iterations.end());
  const double total = std::accumulate(iters.begin(), iters.end(), 0.0);
  r["pcg"] = {{"iterations_mean", iters.empty() ? 0.0 : total / static_cast<double>(iters.size())},
              {"iterations_median", Percentile(iters, 50)},
              {"iterations_p99", Percentile(iters, 99)},
              {"iterations_p999", Percentile(iters, 99.9)},
              {"iterations_max", iters.empty() ? 0.0 : *std::max_element(iters.begin(), iters.end())},
              {"not_converged_steps", summary.not_converged},
              {"tolerance", model.solver.tolerance},
              {"max_iterations", model.solver.max_iterations},
              {"preconditioner", sim::ToString(model.solver.preconditioner)},
              {"ssor_omega", model.solver.ssor_omega},
              {"single_precision_sweeps", model.paired.enabled}};
  r["step_time_us"] = {
      {"median", Percentile(summary.step_us, 50)},
      {"p99", Percentile(summary.step_us, 99)},
      {"max", summary.step_us.empty() ? 0.0 : *std::max_element(summary.step_us.begin(), summary.step_us.end())}};

  const sim::Energies e = sim::ComputeEnergies(model, state);
  r["energies"] = {{"kinetic", e.kinetic},     {"elastic", e.membrane},
                   {"bending", e.bending},     {"gravitational", e.gravitational},
                   {"total", e.total()},       {"unit", "J"}};

  // pin reactions: the force each pin exerts on the cloth
  Eigen::Vector3d pin_total = Eigen::Vector3d::Zero();
  nlohmann::json per_vertex = nlohmann::json::array();
  for (int i : model.pinned) {
    const Eigen::Vector3d f = state.reaction.segment<3>(3 * i);
    pin_total += f;
    per_vertex.push_back({{"vertex", i}, {"force", Vec(f)}});
  }
  const Eigen::Vector3d weight = model.total_mass() * model.gravity;
  r["weight"] = Vec(weight);
  r["pins"] = {{"total", Vec(pin_total)}, {"vertices", std::move(per_vertex)}, {"unit", "N"}};

  // fingers: the force the cloth exerts on each (what the user feels)
  Eigen::Vector3d finger_total = Eigen::Vector3d::Zero();
  nlohmann::json fingers = nlohmann::json::array();
  for (size_t k = 0; k < model.fingers.size(); ++k) {
    const sim::FingerState& f = state.fingers[k];
    finger_total += f.force;
    nlohmann::json history = nlohmann::json::array();
    for (const auto& sample : summary.finger_force[k]) history.push_back(sample);
    fingers.push_back({{"name", model.fingers[k].name},
                       {"radius", model.fingers[k].radius},
                       {"center", Vec(f.center)},
                       {"force", Vec(f.force)},
                       {"contacts", f.contacts},
                       {"sticking", f.num_sticking},
                       {"pinched", f.num_pinched},
                       {"force_history", {{"columns", {"t", "fx", "fy", "fz"}}, {"samples", std::move(history)}}}});
  }
  r["fingers"] = std::move(fingers);
  // pins + weight - finger forces = 0 for a cloth at rest
  const Eigen::Vector3d imbalance = pin_total + weight - finger_total;
  r["balance"] = {{"residual", Vec(imbalance)},
                  {"relative", weight.norm() > 0 ? imbalance.norm() / weight.norm() : 0.0}};
  return r;
}

}  // namespace fabric::tools
