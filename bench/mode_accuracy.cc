// accuracy: error against run time. Four cases, each swept over mesh resolution, time step and
// PCG tolerance one axis at a time around a base setting, and a fifth over the tolerance only:
//   catenary  the 0.20 x 0.05 m strip against Irvine's elastic catenary (static sag);
//   dynamic   the figure-8 cloth falling for 0.12 s against a fine-mesh, small-step CHOLMOD run
//             (positions of the 9 x 9 nodes every grid shares);
//   bending   the heavy-elastica cantilever against its shooting solution (tip position);
//   contact   a fingertip pressed 10 mm into a cloth pinned on four edges against a fine, tightly
//             converged PCG run (the force on the finger, mean over the last 50 ms);
//   stroke    the figure-8 fingertip stroking a 32² cloth against the same run solved at
//             tolerance 1e-9 (the force on the finger over the stroke): the tolerance alone,
//             and the real-time cap on the PCG's iterations a step.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <tuple>

#include "fabric/config.h"
#include "fabric/sim/contact.h"
#include "fabric/sim/state.h"
#include "fabric/sim/step.h"
#include "modes.h"
#include "progress.h"
#include "report.h"
#include "scenes.h"

namespace fabric::bench {

const char* const kAccuracyHelp =
    "fabric-bench accuracy [--quick] [--out DIR]\n"
    "  Error against wall time per simulated second for four cases, each swept over mesh\n"
    "  resolution, time step (0.25..5 ms) and PCG tolerance (1e-1..1e-6) one axis at a time,\n"
    "  and a fifth swept over the tolerance only:\n"
    "    catenary: 0.20 x 0.05 m strip, Poisson 0, pinned x-/x+, sag after 2 s vs Irvine;\n"
    "    dynamic:  the figure-8 cloth (no finger) falling 0.12 s, node positions vs a 49² CHOLMOD\n"
    "              run at dt 0.5 ms;\n"
    "    bending:  the heavy-elastica cantilever (41 x 10 mm, B 1.5e-5 N·m), tip after 2 s vs\n"
    "              the shooting solution;\n"
    "    contact:  an 8 mm fingertip pressed 10 mm into a cloth pinned on four edges, finger\n"
    "              force (mean over the last 50 ms of 0.3 s) vs a 49² PCG run at tolerance 1e-8,\n"
    "              dt 0.5 ms;\n"
    "    stroke:   the figure-8 scene at 32², the force on the fingertip while it strokes\n"
    "              (0.5-1.5 s), RMS difference from the same run at tolerance 1e-9, relative to\n"
    "              the RMS force; swept over the tolerance and, at tolerance 1e-3, over the cap\n"
    "              on the PCG's iterations a step (a real-time budget; 100 elsewhere).\n"
    "  Settings whose median step is under 1 ms with dt <= 1 ms (the 1 kHz budget) are marked.\n"
    "  --quick: shorter runs, fewer settings, coarser references. Writes accuracy.csv,\n"
    "  accuracy_<case>.svg, accuracy.md; exits 1 when a setting's error could not be measured.\n";

namespace {

using Clock = std::chrono::steady_clock;

struct Setting {
  std::string sweep;  // "mesh", "dt", "tolerance", "cap"
  int n;              // resolution (the case says what it means)
  double dt, tol;
  int cap = 0;        // PCG iterations a step at most; 0: the case's own
};

struct Outcome {
  double error = std::nan("");
  long steps = 0;
  double wall_s = 0, sim_s = 0, step_median_us = 0, step_p99_us = 0, step_p999_us = 0, iterations_mean = 0;
  int iterations_max = 0;
  int max_iterations = 0;  // the cap the run had (the model's)
  long not_converged = 0, rejected = 0, energy_corrected = 0;
};

// steps a model for `duration`, timing every step; `observe` sees the state after each step
Outcome Simulate(const sim::Model& model, double duration, const std::function<void(const sim::State&)>& observe,
                 sim::State* final_state) {
  Outcome o;
  sim::State state = sim::MakeState(model);
  std::vector<double> us, its;
  const long steps = std::lround(duration / model.dt);
  us.reserve(static_cast<size_t>(steps));
  for (long k = 0; k < steps; ++k) {
    sim::SetFingersFromPaths(model, state);
    const auto t0 = Clock::now();
    const sim::StepStatus s = sim::Step(model, state);
    const auto t1 = Clock::now();
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    its.push_back(state.last_solve.iterations);
    if (s == sim::StepStatus::kNotConverged) ++o.not_converged;
    if (s == sim::StepStatus::kEnergyGrowth) ++o.energy_corrected;
    if (sim::Rejected(s)) ++o.rejected;
    if (observe) observe(state);
  }
  const TimeStats t = Summarise(us);
  o.steps = steps;
  o.wall_s = t.mean * static_cast<double>(t.samples) * 1e-6;
  o.sim_s = state.time;
  o.step_median_us = t.median;
  o.step_p99_us = t.p99;
  o.step_p999_us = t.p999;
  const TimeStats it = Summarise(its);
  o.iterations_mean = it.mean;
  o.iterations_max = static_cast<int>(it.max);
  o.max_iterations = model.solver.max_iterations;
  if (final_state) *final_state = std::move(state);
  return o;
}

void UseReferenceSolver(sim::SceneSpec& spec) {
#if FABRIC_WITH_SUITESPARSE
  spec.solver.linear_solver = sim::LinearSolverType::kCholmod;
#else
  spec.solver.tolerance = 1e-10;  // no CHOLMOD in this build: a tightly converged PCG instead
  spec.solver.max_iterations = 20000;
  spec.solver.velocity_tolerance = 1e-12;
#endif
}

struct Case {
  std::string name, title, error_label, resolution_label, reference;
  std::vector<Setting> settings;
  // runs one setting; returns the outcome with its error filled in
  std::function<Outcome(const Setting&)> run;
  std::function<void()> prepare;  // computes the reference (timed separately, not plotted)
};

std::vector<Setting> Sweeps(std::vector<int> ns, int n0, std::vector<double> dts, double dt0, std::vector<double> tols,
                            double tol0) {
  std::vector<Setting> s;
  for (int n : ns) s.push_back({"mesh", n, dt0, tol0});
  for (double dt : dts) s.push_back({"dt", n0, dt, tol0});
  for (double tol : tols) s.push_back({"tolerance", n0, dt0, tol});
  return s;
}

// The figure-8 cloth (PaperCloth) at n² vertices, time step dt and PCG tolerance tol, at most
// max_iterations a step (0: PaperCloth's real-time cap)
sim::SceneSpec FigureEightCloth(int n, double dt, double tol, bool finger, int max_iterations = 0) {
  ClothOptions co;
  co.n = n;
  co.dt = dt;
  co.tolerance = tol;
  co.finger = finger;
  if (max_iterations > 0) co.max_iterations = max_iterations;
  return PaperCloth(co);
}

}  // namespace

int RunAccuracy(const BenchOptions& options, const std::string& command) {
  const bool q = options.quick;
  Report report(options, "accuracy", command);
  std::vector<Case> cases;

  // catenary against Irvine
  {
    const double duration = q ? 0.3 : 2.0;
    const Catenary exact = Irvine(0.20, 500.0 * 0.05, 0.2 * 9.81 * 0.05);
    Case c;
    c.name = "catenary";
    c.title = "Catenary strip: sag error against Irvine's closed form";
    c.error_label = "relative sag error";
    c.resolution_label = "vertices along the span";
    c.reference = "Irvine's elastic catenary, sag " + Fixed(1e3 * exact.sag, 4) + " mm";
    c.settings = q ? Sweeps({11, 21}, 21, {1e-3, 5e-3}, 1e-3, {1e-1, 1e-4}, 1e-4)
                   : Sweeps({11, 21, 41, 81}, 41, {0.25e-3, 0.5e-3, 1e-3, 2e-3, 5e-3}, 1e-3,
                            {1e-1, 1e-2, 1e-3, 1e-4, 1e-6}, 1e-4);
    c.run = [=](const Setting& s) {
      const int nx = s.n, ny = (nx - 1) / 4 + 1;
      auto model = Build(CatenaryStrip(nx, ny, s.dt, s.tol));
      if (!model) return Outcome{};
      sim::State state;
      Outcome o = Simulate(*model, duration, {}, &state);
      double z = 0.0;  // mid-span, averaged across the width
      for (int j = 0; j < ny; ++j) z += state.x[3 * ((nx - 1) / 2 + nx * j) + 2];
      o.error = std::abs(-z / ny - exact.sag) / exact.sag;
      return o;
    };
    cases.push_back(c);
  }

  // dynamic cloth against a fine CHOLMOD run
  {
    // CHOLMOD factors every step (about 0.1-0.6 s per step at 65² on this machine, netlib BLAS):
    // the reference is 49², which still shares the 9 x 9 nodes with every tested grid
    const double duration = q ? 0.05 : 0.12;
    const int ref_n = q ? 17 : 49;
    const double ref_dt = 0.5e-3;
    auto reference = std::make_shared<std::vector<Eigen::Vector3d>>();
    // the 9 x 9 nodes shared by every (2^k + 1)² grid
    auto nodes = [](const sim::State& s, int n) {
      std::vector<Eigen::Vector3d> p;
      const int stride = (n - 1) / 8;
      for (int j = 0; j < 9; ++j) {
        for (int i = 0; i < 9; ++i) p.push_back(s.x.segment<3>(3 * (i * stride + n * j * stride)));
      }
      return p;
    };
    auto scene = [](int n, double dt, double tol) { return FigureEightCloth(n, dt, tol, false); };
    Case c;
    c.name = "dynamic";
    c.title = "Falling cloth (figure-8 scene): position error after " + Fixed(duration, 2) + " s";
    c.error_label = "RMS position error of the 9 x 9 shared nodes (mm)";
    c.resolution_label = "vertices per side";
    c.reference = std::to_string(ref_n) + "² CHOLMOD, dt " + Fixed(1e3 * ref_dt, 2) + " ms";
    c.settings = q ? Sweeps({9, 17}, 9, {1e-3, 5e-3}, 1e-3, {1e-1, 1e-4}, 1e-4)
                   : Sweeps({9, 17, 33}, 33, {0.25e-3, 0.5e-3, 1e-3, 2e-3, 5e-3}, 1e-3,
                            {1e-1, 1e-2, 1e-3, 1e-4, 1e-6}, 1e-4);
    c.prepare = [=]() {
      sim::SceneSpec spec = scene(ref_n, ref_dt, 1e-10);
      UseReferenceSolver(spec);
      auto model = Build(spec);
      if (!model) return;
      sim::State state;
      Simulate(*model, duration, {}, &state);
      *reference = nodes(state, ref_n);
    };
    c.run = [=](const Setting& s) {
      auto model = Build(scene(s.n, s.dt, s.tol));
      if (!model || reference->empty()) return Outcome{};
      sim::State state;
      Outcome o = Simulate(*model, duration, {}, &state);
      const std::vector<Eigen::Vector3d> p = nodes(state, s.n);
      double sum = 0.0;
      for (size_t i = 0; i < p.size(); ++i) sum += (p[i] - (*reference)[i]).squaredNorm();
      o.error = 1e3 * std::sqrt(sum / static_cast<double>(p.size()));
      return o;
    };
    cases.push_back(c);
  }

  // bending: the heavy elastica
  {
    const double duration = q ? 0.3 : 2.0, length = 0.041, b = 1.5e-5, w = 0.2 * 9.81;
    Case c;
    c.name = "bending";
    c.title = "Heavy-elastica cantilever: tip error against the shooting solution";
    c.error_label = "tip position error / free length";
    c.resolution_label = "vertices along the strip";
    c.reference = "heavy elastica B θ'' = -w (l - s) cos θ (RK4 shooting), B = 1.5e-5 N·m";
    c.settings = q ? Sweeps({11, 21}, 21, {1e-3, 5e-3}, 1e-3, {1e-1, 1e-4}, 1e-4)
                   : Sweeps({11, 21, 41}, 21, {0.25e-3, 0.5e-3, 1e-3, 2e-3, 5e-3}, 1e-3, {1e-1, 1e-2, 1e-3, 1e-4, 1e-6},
                            1e-4);
    c.run = [=](const Setting& s) {
      auto model = Build(Cantilever(s.n, b, s.dt, s.tol));
      if (!model) return Outcome{};
      sim::State state;
      Outcome o = Simulate(*model, duration, {}, &state);
      const double clamp = ClampPosition(length, s.n), l = length - clamp;
      const Tip exact = HeavyElastica(b, w, l);
      const int tip = s.n - 1 + s.n;  // middle of the free edge
      o.error = std::hypot(state.x[3 * tip] - clamp - exact.x, state.x[3 * tip + 2] - exact.z) / l;
      return o;
    };
    cases.push_back(c);
  }

  // contact: finger force against a fine CHOLMOD run
  {
    // the reference is a tightly converged PCG (relative 1e-8): CHOLMOD at this size costs
    // minutes here (see the dynamic case)
    const double duration = q ? 0.2 : 0.3, depth = 0.010, window = 0.05;
    const int ref_n = q ? 25 : 49;
    const double ref_dt = 0.5e-3;
    auto ref_force = std::make_shared<double>(std::nan(""));
    auto mean_force = [=](const sim::Model& model, Outcome* o) {
      double sum = 0.0;
      long count = 0;
      sim::State state;
      *o = Simulate(
          model, duration,
          [&](const sim::State& s) {
            if (s.time > duration - window + 1e-9) sum += s.fingers[0].force.z(), ++count;
          },
          &state);
      return count > 0 ? sum / static_cast<double>(count) : std::nan("");
    };
    Case c;
    c.name = "contact";
    c.title = "Fingertip press (10 mm): finger force error against a fine reference";
    c.error_label = "relative error of the finger force";
    c.resolution_label = "vertices per side";
    c.reference = std::to_string(ref_n) + "² PCG at relative tolerance 1e-8 (velocity floor 1e-12 m/s), dt 0.5 ms";
    c.settings = q ? Sweeps({17, 25}, 17, {1e-3, 5e-3}, 1e-3, {1e-1, 1e-4}, 1e-4)
                   : Sweeps({17, 25, 33, 41}, 33, {0.5e-3, 1e-3, 2e-3, 5e-3}, 1e-3, {1e-1, 1e-2, 1e-3, 1e-4, 1e-6}, 1e-4);
    c.prepare = [=]() {
      sim::SceneSpec spec = PressedCloth(ref_n, depth, ref_dt, 1e-8);
      spec.solver.max_iterations = 20000;
      spec.solver.velocity_tolerance = 1e-12;  // m/s: keep the absolute floor out of the reference's way
      auto model = Build(spec);
      if (!model) return;
      Outcome o;
      *ref_force = mean_force(*model, &o);
    };
    c.run = [=](const Setting& s) {
      sim::SceneSpec spec = PressedCloth(s.n, depth, s.dt, s.tol);
      spec.solver.max_iterations = 100;  // the real-time cap
      auto model = Build(spec);
      if (!model) return Outcome{};
      Outcome o;
      const double f = mean_force(*model, &o);
      o.error = std::abs(f - *ref_force) / std::abs(*ref_force);
      return o;
    };
    cases.push_back(c);
  }

  // stroke: the haptic signal itself, the force on the figure-8 fingertip while it strokes,
  // against the same mesh and time step solved tightly: what the PCG tolerance alone costs the
  // force a user feels (the mesh's own error is the contact case's)
  {
    const double begin = 0.5, end = q ? 0.7 : 1.5;  // in contact: pressed by 0.5 s, stroking to 1.5 s
    const int n0 = 32;
    // the force on the fingertip at every step of the stroke
    auto forces = [=](const sim::Model& model, Outcome* o) {
      std::vector<Eigen::Vector3d> f;
      *o = Simulate(
          model, end,
          [&](const sim::State& s) {
            if (s.time > begin + 1e-9) f.push_back(s.fingers[0].force);
          },
          nullptr);
      return f;
    };
    auto reference = std::make_shared<std::vector<Eigen::Vector3d>>();
    Case c;
    c.name = "stroke";
    c.title = "Fingertip stroke (figure-8 scene, 32²): finger force error against a tight solve";
    c.error_label = "RMS finger force error / RMS force";
    c.resolution_label = "vertices per side";
    c.reference = "the same mesh and dt 1 ms at relative tolerance 1e-9 (velocity floor 1e-12 m/s); error over " +
                  Fixed(begin, 1) + "-" + Fixed(end, 1) + " s of the stroke";
    for (double tol : q ? std::vector<double>{1e-1, 1e-3} : std::vector<double>{1e-1, 3e-2, 1e-2, 3e-3, 1e-3, 1e-4})
      c.settings.push_back({"tolerance", n0, 1e-3, tol});
    // the real-time budget: the steps after a contact event take 20-28 iterations to 1e-3 (the
    // tail), the others 3-8; what stopping those few early costs the force the user feels
    for (int cap : q ? std::vector<int>{8} : std::vector<int>{6, 8, 10, 12, 16, 20})
      c.settings.push_back({"cap", n0, 1e-3, 1e-3, cap});
    c.prepare = [=]() {
      sim::SceneSpec spec = FigureEightCloth(n0, 1e-3, 1e-9, true, 20000);
      spec.solver.velocity_tolerance = 1e-12;
      auto model = Build(spec);
      if (!model) return;
      Outcome o;
      *reference = forces(*model, &o);
    };
    c.run = [=](const Setting& s) {
      auto model = Build(FigureEightCloth(n0, s.dt, s.tol, true, s.cap));
      if (!model || reference->empty()) return Outcome{};
      Outcome o;
      const std::vector<Eigen::Vector3d> f = forces(*model, &o);
      const std::vector<Eigen::Vector3d>& r = *reference;
      if (f.size() != r.size()) return o;
      double err = 0.0, norm = 0.0;
      for (size_t k = 0; k < r.size(); ++k) err += (f[k] - r[k]).squaredNorm(), norm += r[k].squaredNorm();
      o.error = std::sqrt(err / norm);
      return o;
    };
    cases.push_back(c);
  }

  // run everything
  long total = 0;
  for (const Case& c : cases) total += static_cast<long>(c.settings.size()) + (c.prepare ? 1 : 0);
  Progress bar("accuracy", total, options.progress);
  long done = 0;
  int unmeasured = 0;  // settings whose error came out NaN: the mode fails
  CsvWriter csv({"case", "sweep", "resolution", "dt_ms", "tolerance", "max_iterations", "steps", "sim_time_s",
                 "wall_s", "wall_per_sim_second_s", "step_median_us", "step_p99_us", "step_p999_us",
                 "pcg_iterations_mean", "pcg_iterations_max", "not_converged",
                 "rejected", "energy_corrected", "error", "error_unit", "within_1khz_budget", "reference"});
  std::string md;
  for (Case& c : cases) {
    if (c.prepare) {
      bar.SetLabel(c.name + " reference");
      bar.Update(done);
      const auto t0 = Clock::now();
      c.prepare();
      c.reference += " (computed in " +
                     Fixed(std::chrono::duration<double>(Clock::now() - t0).count(), 1) + " s)";
      ++done;
    }
    std::map<std::string, Series> by_sweep;
    std::string table = "| sweep | resolution | dt (ms) | tolerance | PCG cap | error | wall / sim. s | median step | "
                        "p99.9 step | PCG it. (mean, max) | not converged | 1 kHz |\n"
                        "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    // the base setting is in every sweep: run it once
    std::map<std::tuple<int, double, double, int>, Outcome> ran;
    for (const Setting& s : c.settings) {
      bar.SetLabel(c.name + " " + s.sweep + " " + std::to_string(s.n));
      bar.Update(done++);
      const auto key = std::make_tuple(s.n, s.dt, s.tol, s.cap);
      if (!ran.count(key)) ran[key] = c.run(s);
      const Outcome o = ran[key];
      const int cap = o.max_iterations;
      if (!std::isfinite(o.error)) {
        std::fprintf(stderr, "accuracy: %s %s %d: no error measured (a run or its reference failed)\n", c.name.c_str(),
                     s.sweep.c_str(), s.n);
        ++unmeasured;
      }
      const double per_sim = o.sim_s > 0 ? o.wall_s / o.sim_s : std::nan("");
      const bool budget = o.step_median_us < 1000.0 && s.dt <= 1e-3 + 1e-12 && o.steps > 0;
      csv.Row({c.name, s.sweep, std::to_string(s.n), CsvNumber(1e3 * s.dt), CsvNumber(s.tol), std::to_string(cap),
               std::to_string(o.steps), CsvNumber(o.sim_s), CsvNumber(o.wall_s), CsvNumber(per_sim),
               CsvNumber(o.step_median_us), CsvNumber(o.step_p99_us), CsvNumber(o.step_p999_us),
               CsvNumber(o.iterations_mean), std::to_string(o.iterations_max), std::to_string(o.not_converged),
               std::to_string(o.rejected), std::to_string(o.energy_corrected), CsvNumber(o.error), c.error_label, budget ? "yes" : "no", c.reference});
      Series& ser = by_sweep[s.sweep];
      ser.name = s.sweep == "mesh"        ? "mesh resolution"
                 : s.sweep == "dt"        ? "time step"
                 : s.sweep == "tolerance" ? "PCG tolerance"
                                          : "PCG iteration cap";
      ser.x.push_back(per_sim);
      ser.y.push_back(o.error);
      ser.highlight.push_back(budget);
      ser.labels.push_back(s.sweep == "mesh" ? std::to_string(s.n)
                           : s.sweep == "dt"        ? CsvNumber(1e3 * s.dt) + " ms"
                           : s.sweep == "tolerance" ? CsvNumber(s.tol)
                                                    : "cap " + std::to_string(cap));
      table += "| " + s.sweep + " | " + std::to_string(s.n) + " | " + CsvNumber(1e3 * s.dt) + " | " +
               CsvNumber(s.tol) + " | " + std::to_string(cap) + " | " + CsvNumber(o.error) + " | " +
               Fixed(per_sim, 3) + " s | " + Micros(o.step_median_us) + " | " + Micros(o.step_p999_us) + " | " +
               Fixed(o.iterations_mean, 1) + ", " + std::to_string(o.iterations_max) + " | " +
               std::to_string(o.not_converged) + " | " + (budget ? "yes" : "no") + " |\n";
    }
    LinePlot plot;
    plot.title = c.title;
    plot.x_label = "wall time per simulated second (s)";
    plot.y_label = c.error_label;
    plot.log_x = plot.log_y = true;
    for (const char* k : {"mesh", "dt", "tolerance", "cap"}) {
      if (by_sweep.count(k)) plot.series.push_back(by_sweep[k]);
    }
    plot.lines = {{false, 1.0, "real time"}};
    plot.highlight_label = "median step < 1 ms, dt <= 1 ms";
    report.Svg("accuracy_" + c.name + ".svg", RenderLinePlot(plot));
    int base_n = 0;
    for (const Setting& s : c.settings) {
      if (s.sweep == "dt") base_n = s.n;
    }
    const std::string base =
        base_n > 0 ? ". Base setting of the dt and tolerance sweeps: resolution " + std::to_string(base_n) +
                         ", dt 1 ms, tolerance 1e-4 (the mesh sweep uses dt 1 ms, tolerance 1e-4)"
                   : "; all at " + std::to_string(c.settings.front().n) + ", dt 1 ms: the tolerance swept at "
                     "the case's own cap (the PCG cap column), the cap at tolerance 1e-3";
    md += "### " + c.title + "\n\nReference: " + c.reference + ". Resolution: " + c.resolution_label + base +
          ".\n\n" + table +
          "\n![" + c.name + "](perf/accuracy_" + c.name + ".svg)\n\n";
  }
  bar.Finish();
  report.Csv("accuracy.csv", csv);
  report.Text("Each setting is one run from rest, timed step by step; wall time per simulated second is the sum "
              "of the step times over the simulated time. Circled points fit the 1 kHz haptic budget (median "
              "step under 1 ms at dt <= 1 ms). Viscosity is added where a static answer is compared (catenary: "
              "stretch 10 ms; elastica: bend 50 ms; press: stretch 10 ms) so that the runs settle; it does not "
              "change the equilibrium. The swept tolerance is PCG's relative one; the solver's default absolute floor "
              "(SolverOptions::velocity_tolerance, " + CsvNumber(sim::SolverOptions{}.velocity_tolerance) +
              " m/s) applies to every swept setting.\n\n" + md);
  return report.Finish() && unmeasured == 0 ? 0 : 1;
}

}  // namespace fabric::bench
