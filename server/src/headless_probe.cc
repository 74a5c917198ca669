#include "fabric/server/headless_probe.h"

#include <algorithm>
#include <cmath>

#include "fabric/scene/material_json.h"
#include "fabric/sim/model.h"
#include "fabric/sim/scene.h"
#include "fabric/sim/state.h"
#include "fabric/sim/step.h"

namespace fabric::server {
namespace {

constexpr double kSwatch = 0.10;    // m, square swatch
constexpr int kResolution = 15;     // vertices per side
constexpr double kRadius = 0.008;   // m, fingertip sphere
constexpr double kDt = 1e-3;        // s
constexpr int kSampleEvery = 10;    // steps between recorded samples
// squeeze of the scripted pinch, N: a light pinch (a modelling choice of the script, not a
// measurement; the haptic client takes it from the user's hand instead)
constexpr double kPinchGrip = 1.0;

struct Script {
  std::vector<sim::FingerSpec> fingers;
  std::vector<sim::GridEdge> pinned_edges;
  double duration = 0.0;
  double depth = 0.0;  // intended indentation of the index finger below the rest plane, m
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.81);  // m/s²
};

sim::FingerSpec Finger(const char* name, std::vector<sim::Keyframe> path, double grip = 0.0) {
  sim::FingerSpec f;
  f.grip = grip;
  f.name = name;
  f.radius = kRadius;
  f.path = std::move(path);
  f.friction_static = 0.3;
  f.friction_kinetic = 0.25;
  return f;
}

// the centre starts one radius plus 5 mm above the cloth and goes to `depth` below it
Script MakeScript(Probe probe) {
  using V = Eigen::Vector3d;
  const double c = kSwatch / 2;
  const double above = kRadius + 0.005;
  Script s;
  switch (probe) {
    case Probe::kPress:
      s.depth = 0.008;
      s.pinned_edges = {sim::GridEdge::kXMinus, sim::GridEdge::kXPlus, sim::GridEdge::kYMinus, sim::GridEdge::kYPlus};
      s.fingers = {Finger("index", {{0.0, V(c, c, above)}, {0.4, V(c, c, kRadius - s.depth)},
                                    {0.6, V(c, c, kRadius - s.depth)}, {1.0, V(c, c, above)}})};
      s.duration = 1.2;
      break;
    case Probe::kStroke:
      s.depth = 0.004;
      s.pinned_edges = {sim::GridEdge::kXMinus, sim::GridEdge::kXPlus, sim::GridEdge::kYMinus, sim::GridEdge::kYPlus};
      s.fingers = {Finger("index", {{0.0, V(c - 0.02, c, above)}, {0.3, V(c - 0.02, c, kRadius - s.depth)},
                                    {0.9, V(c + 0.02, c, kRadius - s.depth)}, {1.2, V(c + 0.02, c, above)}})};
      s.duration = 1.4;
      break;
    case Probe::kPinch: {
      // a swatch hanging from its top edge (y+) with gravity in its plane, pinched from both
      // faces 1.5 cm above its free hem
      const double y = 0.015;
      const double gap = kRadius - 0.001;  // centres end 1 mm closer than touching the plane
      s.depth = 0.0;
      s.gravity = Eigen::Vector3d(0.0, -9.81, 0.0);
      s.pinned_edges = {sim::GridEdge::kYPlus};
      s.fingers = {Finger("index", {{0.0, V(c, y, above)}, {0.4, V(c, y, gap)}, {0.8, V(c, y, gap)}, {1.1, V(c, y, above)}},
                          kPinchGrip),
                   Finger("thumb", {{0.0, V(c, y, -above)}, {0.4, V(c, y, -gap)}, {0.8, V(c, y, -gap)}, {1.1, V(c, y, -above)}},
                          kPinchGrip)};
      s.duration = 1.2;
      break;
    }
  }
  return s;
}

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

const char* ToString(Probe probe) {
  switch (probe) {
    case Probe::kPress: return "press";
    case Probe::kStroke: return "stroke";
    case Probe::kPinch: return "pinch";
  }
  return "?";
}

Result<Probe> ProbeFromString(const std::string& name) {
  for (Probe p : {Probe::kPress, Probe::kStroke, Probe::kPinch}) {
    if (name == ToString(p)) return p;
  }
  return Error{"unknown probe '" + name + "' (expected press, stroke or pinch)"};
}

Result<nlohmann::json> RunProbe(const sim::Material& material, Probe probe, const ProbeFabric& fabric,
                                const JobControl& control) {
  const Script script = MakeScript(probe);
  auto grid = sim::MakeGrid(kSwatch, kSwatch, kResolution, kResolution);
  if (!grid) return Error{grid.error()};
  sim::SceneSpec spec;
  spec.mesh = std::move(grid.value());
  spec.material = material;
  spec.dt = kDt;
  spec.gravity = script.gravity;
  spec.solver.max_iterations = 400;  // the pinch hit the default cap of 100 in most steps
  spec.fingers = script.fingers;
  for (auto edge : script.pinned_edges) {
    for (int v : sim::GridEdgeVertices(spec.mesh, edge)) spec.pinned.push_back(v);
  }
  std::sort(spec.pinned.begin(), spec.pinned.end());
  spec.pinned.erase(std::unique(spec.pinned.begin(), spec.pinned.end()), spec.pinned.end());
  auto model = sim::Compile(spec);
  if (!model) return Error{"the solver refused the probe scene: " + model.error()};
  sim::State state = sim::MakeState(*model);

  // fingertip contact exists when the solver allocated one FingerState per scene finger
  if (state.fingers.size() != script.fingers.size()) {
    return Error{"this solver build has no fingertip contact, so a probe has no forces to report"};
  }
  const int steps = static_cast<int>(std::lround(script.duration / kDt));
  const size_t nf = script.fingers.size();
  // cloth measures along gravity: sag = the largest displacement downwards from rest, support =
  // what the pins hold up (the swatch's weight once it has settled and no finger pushes)
  const Eigen::Vector3d down = script.gravity.normalized();
  nlohmann::json t_samples = nlohmann::json::array(), sag = nlohmann::json::array(),
                 support = nlohmann::json::array();
  std::vector<nlohmann::json> positions(nf, nlohmann::json::array()), forces(nf, nlohmann::json::array());
  std::vector<double> peak_normal(nf, 0.0), peak_force(nf, 0.0);
  double drag_sum = 0.0;  // stroke: the force against the motion while the finger slides
  long drag_steps = 0, pinched_steps = 0, not_converged = 0, energy_corrected = 0;
  int max_iterations = 0;

  for (int step = 0; step < steps; ++step) {
    if (control.ShouldStop()) {
      return Error{control.TimedOut() ? "the probe ran past its time limit" : "cancelled"};
    }
    sim::SetFingersFromPaths(*model, state);  // centre at the step's start, mean velocity over it
    const sim::StepStatus status = sim::Step(*model, state);
    if (status == sim::StepStatus::kNotConverged) ++not_converged;
    if (status == sim::StepStatus::kEnergyGrowth) ++energy_corrected;
    max_iterations = std::max(max_iterations, state.last_solve.iterations);
    for (size_t k = 0; k < nf; ++k) {
      const auto& f = state.fingers[k];
      peak_normal[k] = std::max(peak_normal[k], std::abs(f.force.z()));
      peak_force[k] = std::max(peak_force[k], f.force.norm());
      if (k == 0 && probe == Probe::kStroke && f.velocity.x() > 0.0 && !f.contacts.empty()) {
        drag_sum += -f.force.x();  // the cloth pulls the finger back, against +x
        ++drag_steps;
      }
    }
    if (nf == 2 && state.fingers[0].num_pinched > 0) ++pinched_steps;
    if ((step + 1) % kSampleEvery != 0) continue;
    // sample
    t_samples.push_back(state.time);
    double deepest = 0.0, held = 0.0;
    for (int i = 0; i < model->num_vertices; ++i) {
      deepest = std::max(deepest, (state.x.segment<3>(3 * i) - model->rest_positions[static_cast<size_t>(i)]).dot(down));
    }
    for (int v : model->pinned) held -= state.reaction.segment<3>(3 * v).dot(down);
    sag.push_back(deepest);
    support.push_back(held);
    for (size_t k = 0; k < nf; ++k) {
      positions[k].push_back(Vec(state.fingers[k].center));
      forces[k].push_back(Vec(state.fingers[k].force));
    }
  }

  nlohmann::json fingers = nlohmann::json::array();
  for (size_t k = 0; k < nf; ++k) {
    fingers.push_back({{"name", script.fingers[k].name}, {"t", t_samples}, {"position", positions[k]},
                       {"force", forces[k]}});
  }
  auto or_null = [](bool ok, double v) { return ok ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json summary = {
      {"contact_available", true},
      {"peak_normal_force_N", peak_normal[0]},
      {"peak_force_N", peak_force[0]},
      {"indentation_depth_m", or_null(script.depth > 0, script.depth)},
      {"indentation_stiffness_N_per_m", or_null(script.depth > 0, peak_normal[0] / std::max(script.depth, 1e-12))},
      {"mean_drag_force_N", or_null(drag_steps > 0, drag_sum / std::max<long>(drag_steps, 1))},
      {"pinch_grip_N", or_null(nf == 2, kPinchGrip)},
      {"pinched_steps", or_null(nf == 2, static_cast<double>(pinched_steps))},
      {"final_sag_m", sag.empty() ? nlohmann::json(nullptr) : sag.back()},
      {"final_pin_support_N", support.empty() ? nlohmann::json(nullptr) : support.back()},
      {"weight_N", model->total_mass() * script.gravity.norm()},
      {"steps", steps},
      {"rejected_steps", state.rejected_steps},
      {"not_converged_steps", not_converged},
      {"energy_corrected_steps", energy_corrected}};
  nlohmann::json notes = nlohmann::json::array();
  notes.push_back(std::string("probe '") + ToString(probe) + "' on a 10 x 10 cm swatch, " +
                  std::to_string(kResolution) + " x " + std::to_string(kResolution) +
                  " vertices, dt = 1 ms, fingertip radius 8 mm, friction 0.3 static / 0.25 kinetic");
  if (probe == Probe::kPinch) notes.push_back("the pinch squeeze is the script's 1 N, not a measurement");
  return nlohmann::json{{"fabric", {{"id", fabric.id}, {"version", fabric.version}}},
                        {"origin", "headless"},
                        {"probe", ToString(probe)},
                        {"dt", kDt},
                        {"duration_s", state.time},
                        {"material", scene::MaterialToJson(material)},
                        {"fingers", fingers},
                        {"cloth", {{"t", t_samples}, {"sag", sag}, {"pin_support", support}}},
                        {"summary", summary},
                        {"solver", {{"linear_solver", "pcg"}, {"max_iterations_seen", max_iterations}}},
                        {"notes", notes}};
}

}  // namespace fabric::server
