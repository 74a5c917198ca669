// trimming: the same cloth with and without bending, viscosity and fingers, to show that a
// scene pays only for the terms its Model was compiled with (model.components).
#include <algorithm>
#include <cstdio>

#include "fabric/sim/state.h"
#include "modes.h"
#include "progress.h"
#include "report.h"
#include "scenes.h"
#include "timed_run.h"

namespace fabric::bench {

const char* const kTrimmingHelp =
    "fabric-bench trimming [--quick] [--full] [--steps N] [--tolerance T] [--out DIR]\n"
    "  The figure-8 cloth (32²; --full: also 64²) compiled with every combination of\n"
    "  bending, viscosity and one fingertip, and the median/p99 step time of each with its PCG\n"
    "  iterations, its update/PCG/rest split and the components the Model reports. Default 600\n"
    "  timed steps (--quick 200).\n"
    "  Writes trimming.csv, trimming.svg, trimming.md.\n";

int RunTrimming(const BenchOptions& options, const std::string& command) {
  const std::vector<int> sizes = options.full ? std::vector<int>{32, 64} : std::vector<int>{32};
  const long steps = options.steps > 0 ? options.steps : options.quick ? 200 : 600;
  const long split_steps = std::max(100L, steps / 4);
  const long warmup = 500;  // into the fingertip's contact phase (see scaling)
  struct Variant {
    bool bending, damping, finger;
  };
  std::vector<Variant> variants;
  for (int mask = 0; mask < 8; ++mask) variants.push_back({(mask & 1) != 0, (mask & 2) != 0, (mask & 4) != 0});

  Report report(options, "trimming", command);
  CsvWriter csv({"n", "vertices", "bending", "viscosity", "finger", "components", "timed_steps", "median_us",
                 "p99_us", "pcg_iterations_mean", "update_median_us", "pcg_median_us", "rest_median_us",
                 "pcg_us_per_iteration"});
  Progress bar("trimming", static_cast<long>(sizes.size() * variants.size()) * (steps + split_steps + 2 * warmup),
               options.progress);
  long done = 0;
  BarPlot plot;
  plot.title = "Scene trimming: median step time by the terms a scene uses";
  plot.x_label = "terms in the model (m: membrane, b: bending, v: viscosity, f: fingertip)";
  plot.y_label = "median wall time per step (µs)";
  std::string table =
      "| vertices | components | median step | p99 | update | PCG | rest | PCG iterations (mean) | PCG per iteration |\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  for (const Variant& v : variants) {
    plot.categories.push_back(std::string("m") + (v.bending ? "b" : "") + (v.damping ? "v" : "") + (v.finger ? "f" : ""));
  }
  for (int n : sizes) {
    Series s = NamedSeries(std::to_string(n) + "²");
    for (const Variant& v : variants) {
      ClothOptions co;
      co.n = n;
      co.bending = v.bending;
      co.damping = v.damping;
      co.finger = v.finger;
      co.tolerance = options.tolerance;
      auto model = Build(PaperCloth(co));
      if (!model) {
        std::fprintf(stderr, "error: %s\n", model.error().c_str());
        return 1;
      }
      std::string comps;
      for (const std::string& c : model->components.Names()) comps += (comps.empty() ? "" : "+") + c;
      bar.SetLabel(std::to_string(n) + "² " + comps);
      sim::State state = sim::MakeState(*model);
      const StepTimes t = TimeSteps(*model, state, warmup, steps, [&](long k) { bar.Update(done + k); });
      done += steps + warmup;
      sim::State state2 = sim::MakeState(*model);
      const SplitTimes sp = TimeSplit(*model, state2, warmup, split_steps, [&](long k) { bar.Update(done + k); });
      done += split_steps + warmup;
      const TimeStats st = Summarise(t.step_us), it = Summarise(t.iterations);
      const TimeStats su = Summarise(sp.update_us), spcg = Summarise(sp.pcg_us), sr = Summarise(sp.rest_us);
      // mean PCG time over mean iterations of the same (split) pass
      double split_iterations = 0.0;
      for (double x : sp.iterations) split_iterations += x;
      split_iterations /= std::max<size_t>(sp.iterations.size(), 1);
      const double per_iteration = split_iterations > 0 ? spcg.mean / split_iterations : 0.0;
      csv.Row({std::to_string(n), std::to_string(model->num_vertices), v.bending ? "yes" : "no",
               v.damping ? "yes" : "no", v.finger ? "yes" : "no", comps, std::to_string(st.samples),
               CsvNumber(st.median), CsvNumber(st.p99), CsvNumber(it.mean), CsvNumber(su.median),
               CsvNumber(spcg.median), CsvNumber(sr.median), CsvNumber(per_iteration)});
      s.y.push_back(st.median);
      table += "| " + std::to_string(n) + "² | " + comps + " | " + Micros(st.median) + " | " + Micros(st.p99) + " | " +
               Micros(su.median) + " | " + Micros(spcg.median) + " | " + Micros(sr.median) + " | " +
               Fixed(it.mean, 1) + " | " + Micros(per_iteration) + " |\n";
    }
    plot.series.push_back(s);
  }
  bar.Finish();
  report.Csv("trimming.csv", csv);
  report.Svg("trimming.svg", RenderBarPlot(plot));
  report.Text("The figure-8 cloth (pinned x-, y-, gravity, dt 1 ms, PCG tolerance " + CsvNumber(options.tolerance) +
              ") compiled with and without bending, viscosity and the fingertip; components as the Model reports "
              "them. A term changes the dynamics too, so the PCG iteration count changes with it: the time per "
              "PCG iteration (mean PCG time / mean iterations, from the instrumented pass; the PCG phase includes "
              "the preconditioner's build) and the update (contacts, forces, rotations, assembly) separate the cost "
              "of a term from its effect on convergence. Update, PCG and rest are medians of a second pass timed as "
              "in the scaling mode (sim::StepPhases).\n\n" + table + "\n![trimming](perf/trimming.svg)\n\n");
  return report.Finish() ? 0 : 1;
}

}  // namespace fabric::bench
