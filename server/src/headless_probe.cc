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

struct Script {
  std::vector<sim::FingerSpec> fingers;
  std::vector<sim::GridEdge> pinned_edges;
  double duration = 0.0;
  double depth = 0.0;  // intended indentation of the index finger below the rest plane, m
};

sim::FingerSpec Finger(const char* name, std::vector<sim::Keyframe> path) {
  sim::FingerSpec f;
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
      // swatch pinned along y-, hanging free at y+; pinch 1.5 cm in from the free edge
      const double y = kSwatch - 0.015;
      const double gap = kRadius - 0.001;  // centres end 1 mm closer than touching the plane
      s.depth = 0.0;
      s.pinned_edges = {sim::GridEdge::kYMinus};
      s.fingers = {Finger("index", {{0.0, V(c, y, above)}, {0.4, V(c, y, gap)}, {0.8, V(c, y, gap)}, {1.1, V(c, y, above)}}),
                   Finger("thumb", {{0.0, V(c, y, -above)}, {0.4, V(c, y, -gap)}, {0.8, V(c, y, -gap)}, {1.1, V(c, y, -above)}})};
      s.duration = 1.2;
      break;
    }
  }
  return s;
}

// the path's centre and velocity at t: linear between keyframes, held outside them
void PathAt(const sim::FingerSpec& f, double t, Eigen::Vector3d& center, Eigen::Vector3d& velocity) {
  const auto& p = f.path;
  velocity.setZero();
  if (t <= p.front().t) {
    center = p.front().center;
    return;
  }
  for (size_t i = 1; i < p.size(); ++i) {
    if (t <= p[i].t) {
      const double span = p[i].t - p[i - 1].t;
      const double a = (t - p[i - 1].t) / span;
      center = (1 - a) * p[i - 1].center + a * p[i].center;
      velocity = (p[i].center - p[i - 1].center) / span;
      return;
    }
  }
  center = p.back().center;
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
  spec.fingers = script.fingers;
  for (auto edge : script.pinned_edges) {
    for (int v : sim::GridEdgeVertices(spec.mesh, edge)) spec.pinned.push_back(v);
  }
  std::sort(spec.pinned.begin(), spec.pinned.end());
  spec.pinned.erase(std::unique(spec.pinned.begin(), spec.pinned.end()), spec.pinned.end());
  auto model = sim::Compile(spec);
  if (!model) return Error{"the solver refused the probe scene: " + model.error()};
  sim::State state = sim::MakeState(*model);

  // contact is available when the solver allocated one FingerState per scene finger
  const bool contact = state.fingers.size() == script.fingers.size();
  const int steps = static_cast<int>(std::lround(script.duration / kDt));
  nlohmann::json t_samples = nlohmann::json::array(), min_z = nlohmann::json::array(),
                 pin_z = nlohmann::json::array();
  std::vector<nlohmann::json> positions(script.fingers.size(), nlohmann::json::array());
  std::vector<nlohmann::json> forces(script.fingers.size(), nlohmann::json::array());
  std::vector<double> peak_normal(script.fingers.size(), 0.0);
  long not_converged = 0;
  int max_iterations = 0;

  for (int step = 0; step < steps; ++step) {
    if (control.ShouldStop()) {
      return Error{control.TimedOut() ? "the probe ran past its time limit" : "cancelled"};
    }
    const double t = state.time;
    std::vector<Eigen::Vector3d> centers(script.fingers.size());
    for (size_t k = 0; k < script.fingers.size(); ++k) {
      Eigen::Vector3d v;
      PathAt(script.fingers[k], t + kDt, centers[k], v);  // where the finger is at the step's end
      if (contact) {
        state.fingers[k].center = centers[k];
        state.fingers[k].velocity = v;
      }
    }
    const sim::StepStatus status = sim::Step(*model, state);
    if (status == sim::StepStatus::kNotConverged) ++not_converged;
    max_iterations = std::max(max_iterations, state.last_solve.iterations);
    if ((step + 1) % kSampleEvery != 0) continue;
    // sample
    t_samples.push_back(state.time);
    double lowest = 0.0, reaction = 0.0;
    for (int i = 0; i < model->num_vertices; ++i) lowest = std::min(lowest, state.x[3 * i + 2]);
    for (int v : model->pinned) reaction += state.reaction[3 * v + 2];
    min_z.push_back(lowest);
    pin_z.push_back(reaction);
    for (size_t k = 0; k < script.fingers.size(); ++k) {
      positions[k].push_back(Vec(centers[k]));
      if (!contact) continue;
      const Eigen::Vector3d f = state.fingers[k].force;
      forces[k].push_back(Vec(f));
      peak_normal[k] = std::max(peak_normal[k], std::abs(f.z()));
    }
  }

  nlohmann::json fingers = nlohmann::json::array();
  for (size_t k = 0; k < script.fingers.size(); ++k) {
    fingers.push_back({{"name", script.fingers[k].name}, {"t", t_samples}, {"position", positions[k]},
                       {"force", contact ? forces[k] : nlohmann::json(nullptr)}});
  }
  const double weight = model->total_mass() * 9.81;
  nlohmann::json summary = {
      {"contact_available", contact},
      {"peak_normal_force_N", contact ? nlohmann::json(peak_normal[0]) : nlohmann::json(nullptr)},
      {"indentation_stiffness_N_per_m",
       contact && script.depth > 0 ? nlohmann::json(peak_normal[0] / script.depth) : nlohmann::json(nullptr)},
      {"final_min_z_m", min_z.empty() ? nlohmann::json(nullptr) : min_z.back()},
      {"final_pin_reaction_z_N", pin_z.empty() ? nlohmann::json(nullptr) : pin_z.back()},
      {"weight_N", weight},
      {"steps", steps},
      {"rejected_steps", state.rejected_steps},
      {"not_converged_steps", not_converged}};
  nlohmann::json notes = nlohmann::json::array();
  notes.push_back(std::string("probe '") + ToString(probe) + "' on a 10 x 10 cm swatch, " +
                  std::to_string(kResolution) + " x " + std::to_string(kResolution) + " vertices, dt = 1 ms");
  if (!contact) {
    notes.push_back(
        "fingertip contact is not implemented in this build's solver (State.fingers is empty): the "
        "cloth was simulated under gravity and pins only, finger paths are recorded, forces are null");
  }
  return nlohmann::json{{"fabric", {{"id", fabric.id}, {"version", fabric.version}}},
                        {"origin", "headless"},
                        {"probe", ToString(probe)},
                        {"dt", kDt},
                        {"duration_s", state.time},
                        {"material", scene::MaterialToJson(material)},
                        {"fingers", fingers},
                        {"cloth", {{"t", t_samples}, {"min_z", min_z}, {"pin_reaction_z", pin_z}}},
                        {"summary", summary},
                        {"solver", {{"linear_solver", "pcg"}, {"max_iterations_seen", max_iterations}}},
                        {"notes", notes}};
}

}  // namespace fabric::server
