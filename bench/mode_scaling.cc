// scaling: the paper's figure 9 regenerated — step time against vertex count, split into the
// update (rotations, forces, assembly), the PCG solve and the rest.
#include <cstdio>

#include "fabric/sim/state.h"
#include "heap_usage.h"
#include "modes.h"
#include "progress.h"
#include "report.h"
#include "scenes.h"
#include "timed_run.h"

namespace fabric::bench {

const char* const kScalingHelp =
    "fabric-bench scaling [--quick] [--full] [--steps N] [--threads 1|2] [--tolerance T]\n"
    "                     [--max-iterations N] [--per-step] [--out DIR]\n"
    "  Step time of the figure-8 scene (examples/figure8-press.json at 16², 32², 64², 128²: the\n"
    "  paper's cloth with bending and viscosity, edges x- and y- pinned, dt 1 ms, PCG tolerance T,\n"
    "  default 1e-3, at most N iterations a step, default 100) while its fingertip presses and\n"
    "  strokes (t = 0.5 s to 2 s): median, p99, p99.9 of every step timed alone, and the split\n"
    "  into update / PCG / rest (medians of a second, instrumented pass); and the line of the\n"
    "  step's time against its PCG iterations (the work besides them, and one more). --quick:\n"
    "  16² and 32², 300 steps. --steps N: timed steps per size (default 1500, 1000 at 128²),\n"
    "  after 500 untimed steps. --size N: that grid only.\n"
    "  Writes scaling.csv, scaling_{split,parts,tail,iterations}.svg, scaling.md; with --per-step\n"
    "  also scaling_steps_N.csv: each timed step's time, PCG iterations, contact vertices and the\n"
    "  vertices the fingertip caught and let go of in it (the events behind the PCG's tail), its\n"
    "  PCG solves, the start's residual over the zero guess's, the zero guess's residual (the\n"
    "  tolerance's reference, in the preconditioner's norm) and whether it started in the plane.\n";

namespace {

// the default preconditioner (one and two threads alike)
std::string PreconditionerName() { return sim::ToString(sim::SolverOptions{}.preconditioner); }

}  // namespace

int RunScaling(const BenchOptions& options, const std::string& command) {
  std::vector<int> sizes = options.quick ? std::vector<int>{16, 32} : std::vector<int>{16, 32, 64, 128};
  if (options.size > 0) sizes = {options.size};
  auto steps_for = [&](int n) -> long {
    if (options.steps > 0) return options.steps;
    if (options.quick) return 300;
    return n <= 64 ? 1500 : 1000;
  };
  const long warmup = 500;  // the fingertip reaches the cloth at about 0.45 s
  long total = 0;
  for (int n : sizes) total += warmup * 2 + steps_for(n) + std::max(200L, steps_for(n) / 4);

  Report report(options, "scaling", command);
  CsvWriter csv({"n", "vertices", "threads", "components", "timed_steps", "median_us", "p99_us", "p999_us", "mean_us",
                 "max_us", "split_steps", "split_step_median_us", "update_median_us", "pcg_median_us",
                 "rest_median_us", "pcg_iterations_median", "pcg_iterations_mean", "not_converged", "rejected",
                 "energy_corrected", "heap_bytes_per_vertex", "contact_vertices_mean", "step_fixed_us",
                 "step_iteration_us", "pcg_iterations_p999"});
  std::vector<std::string> cats;
  Series update = NamedSeries("update (contacts, forces, rotations, assembly)"), pcg = NamedSeries("PCG (preconditioner and solve)"),
         rest = NamedSeries("rest");
  Series med = NamedSeries("median"), p99 = NamedSeries("p99"), p999 = NamedSeries("p99.9");
  std::vector<Series> iteration_lines;  // each size's step time against its iterations: points, line
  std::string table =
      "| vertices | timed steps | median | p99 | p99.9 | update | PCG | rest | step: other work + per iteration | PCG "
      "iterations (median) | steps at the iteration cap | contact vertices (mean) | heap per vertex |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  Progress bar("scaling", total, options.progress);
  long done = 0;
  for (int n : sizes) {
    ClothOptions co;
    co.n = n;
    co.tolerance = options.tolerance;
    co.max_iterations = options.max_iterations;
    sim::SceneSpec spec = PaperCloth(co);
    if (Status s = ApplyThreads(spec.solver, options.threads); !s) {
      std::fprintf(stderr, "error: %s\n", s.error().c_str());
      return 2;
    }
    const long long heap0 = HeapBytesInUse();
    auto model = Build(spec);
    if (!model) {
      std::fprintf(stderr, "error: %d²: %s\n", n, model.error().c_str());
      return 1;
    }
    sim::State state = sim::MakeState(*model);
    const double bytes_per_vertex = static_cast<double>(HeapBytesInUse() - heap0) / model->num_vertices;
    bar.SetLabel(std::to_string(n) + "² step times");
    const long steps = steps_for(n);
    const StepTimes times = TimeSteps(*model, state, warmup, steps, [&](long k) { bar.Update(done + k); });
    done += warmup + steps;
    bar.SetLabel(std::to_string(n) + "² split");
    sim::State state2 = sim::MakeState(*model);
    const long split_steps = std::max(200L, steps / 4);
    const SplitTimes split = TimeSplit(*model, state2, warmup, split_steps, [&](long k) { bar.Update(done + k); });
    done += warmup + split_steps;

    const TimeStats st = Summarise(times.step_us), it = Summarise(times.iterations);
    const TimeStats ss = Summarise(split.step_us), su = Summarise(split.update_us), sp = Summarise(split.pcg_us),
                    sr = Summarise(split.rest_us);
    const IterationLine line = FitIterationLine(times.iterations, times.solves, times.step_us);
    auto if_valid = [&](double v) { return line.valid ? CsvNumber(v) : std::string(); };
    std::string comps;
    for (const std::string& c : model->components.Names()) comps += (comps.empty() ? "" : "+") + c;
    csv.Row({std::to_string(n), std::to_string(model->num_vertices), std::to_string(options.threads), comps,
             std::to_string(st.samples), CsvNumber(st.median), CsvNumber(st.p99), CsvNumber(st.p999),
             CsvNumber(st.mean), CsvNumber(st.max), std::to_string(ss.samples), CsvNumber(ss.median),
             CsvNumber(su.median), CsvNumber(sp.median), CsvNumber(sr.median), CsvNumber(it.median),
             CsvNumber(it.mean), std::to_string(times.not_converged), std::to_string(times.rejected),
             std::to_string(times.energy_corrected), CsvNumber(bytes_per_vertex),
             CsvNumber(Summarise(times.contacts).mean), if_valid(line.fixed_us), if_valid(line.iteration_us),
             CsvNumber(it.p999)});
    if (options.per_step) {
      CsvWriter steps_csv({"step", "time_s", "step_us", "pcg_iterations", "contact_vertices", "caught", "released",
                              "solves", "start_residual_ratio", "zero_guess_residual", "plane"});
      for (size_t k = 0; k < times.step_us.size(); ++k) {
        steps_csv.Row({std::to_string(warmup + static_cast<long>(k) + 1),
                       CsvNumber((warmup + static_cast<double>(k) + 1) * model->dt), CsvNumber(times.step_us[k]),
                       CsvNumber(times.iterations[k]), CsvNumber(times.contacts[k]), CsvNumber(times.caught[k]),
                       CsvNumber(times.released[k]), CsvNumber(times.solves[k]),
                       CsvNumber(times.start_ratio[k]), CsvNumber(times.zero_guess_residual[k]),
                       CsvNumber(times.plane[k])});
      }
      report.Csv("scaling_steps_" + std::to_string(n) + ".csv", steps_csv);
    }
    if (line.valid) {
      Series points = NamedSeries(std::to_string(n) + "² (median of each count)", Mark::kPoints);
      points.x = line.counts, points.y = line.medians;
      Series fit = NamedSeries(std::to_string(n) + "²: " + Micros(line.fixed_us) + " + " +
                               Micros(line.iteration_us) + " an iteration", Mark::kLine);
      for (double k = line.counts.front(); k <= line.counts.back(); k += 1.0) {
        fit.x.push_back(k);
        fit.y.push_back(line.fixed_us + k * line.iteration_us);
      }
      iteration_lines.push_back(std::move(points));
      iteration_lines.push_back(std::move(fit));
    }
    cats.push_back(std::to_string(n) + "²");
    update.y.push_back(su.median);
    pcg.y.push_back(sp.median);
    rest.y.push_back(sr.median);
    const double nv = model->num_vertices;
    med.x.push_back(nv), med.y.push_back(st.median);
    p99.x.push_back(nv), p99.y.push_back(st.p99);
    p999.x.push_back(nv), p999.y.push_back(st.p999);
    table += "| " + std::to_string(n) + "² = " + std::to_string(model->num_vertices) + " | " +
             std::to_string(st.samples) + " | " + Micros(st.median) + " | " + Micros(st.p99) + " | " +
             Micros(st.p999) + " | " + Micros(su.median) + " | " + Micros(sp.median) + " | " +
             Micros(sr.median) + " | " +
             (line.valid ? Micros(line.fixed_us) + " + " + Micros(line.iteration_us) : std::string("not fitted")) +
             " | " + Fixed(it.median, 0) + " | " + std::to_string(times.not_converged) + " | " +
             Fixed(Summarise(times.contacts).mean, 1) + " | " +
             Fixed(bytes_per_vertex, 0) + " B (" + Fixed(bytes_per_vertex / 8, 0) + " doubles) |\n";
  }
  bar.Finish();

  report.Csv("scaling.csv", csv);
  BarPlot split_plot;
  split_plot.title = "Step time split (median per part), figure-8 scene, " + std::to_string(options.threads) +
                     " thread";
  split_plot.x_label = "grid (vertices)";
  split_plot.y_label = "time per step (µs)";
  split_plot.categories = cats;
  split_plot.series = {update, pcg, rest};
  split_plot.stacked = true;
  report.Svg("scaling_split.svg", RenderBarPlot(split_plot));
  LinePlot tail;
  tail.title = "Step time against size, figure-8 scene, dt 1 ms";
  tail.x_label = "vertices";
  tail.y_label = "wall time per step (µs)";
  tail.log_x = tail.log_y = true;
  tail.series = {med, p99, p999};
  tail.lines = {{true, 1000.0, "1 ms (1 kHz)"}};
  report.Svg("scaling_tail.svg", RenderLinePlot(tail));
  LinePlot parts;
  parts.title = "Step parts against size (medians), figure-8 scene";
  parts.x_label = "vertices";
  parts.y_label = "wall time per step (µs)";
  parts.log_x = parts.log_y = true;
  parts.series = {med, update, pcg, rest};
  parts.series[0].name = "whole step";
  for (size_t k = 1; k < parts.series.size(); ++k) parts.series[k].x = med.x;
  report.Svg("scaling_parts.svg", RenderLinePlot(parts));
  LinePlot against_iterations;
  against_iterations.title = "Step time against the step's PCG iterations, figure-8 scene, " +
                             std::to_string(options.threads) + " thread";
  against_iterations.x_label = "PCG iterations of the step (one solve)";
  against_iterations.y_label = "wall time per step (µs)";
  against_iterations.log_y = true;
  against_iterations.series = iteration_lines;
  against_iterations.lines = {{true, 1000.0, "1 ms (1 kHz)"}};
  report.Svg("scaling_iterations.svg", RenderLinePlot(against_iterations));

  report.Text("Figure-8 scene (examples/figure8-press.json, any resolution): 20 x 20 cm, the paper's cloth "
              "(density 0.2 kg/m², stretch 500/400/40 N/m, Poisson 0.3, bending 1.5e-5/1.2e-5 N·m, viscosity "
              "2 ms/2 ms), edges x- and y- pinned, an 8 mm fingertip pressing 1 cm below the plane and stroking "
              "along the warp; steps timed from t = " + Fixed(warmup * 1e-3, 1) + " s (in contact), dt 1 ms, "
              "PCG tolerance " + CsvNumber(options.tolerance) + ", at most " + std::to_string(options.max_iterations) + " iterations, warm start. Threads: " + std::to_string(options.threads) +
              " (preconditioner: " + PreconditionerName() + ")." +
              " Each step is timed alone (steady_clock); the split comes from a second pass in which the step "
              "reads the clock at the end of its phases (sim::StepPhases: update = the contacts and "
              "ComputeForces, PCG = the preconditioner and the solves, rest = the rest, the energy guard "
              "included). The step's other work and its cost per PCG iteration: the line through the timed steps' "
              "times against their iterations (the steps run from a few to 30 or more, as the fingertip catches "
              "and lets go of vertices), over the steps that solved once, each count's median one point weighted "
              "by its steps. Heap per vertex: the "
              "growth of glibc's heap in use (mallinfo2) over Compile + MakeState, divided by the vertex count "
              "(the paper's model: 607 floats per vertex).\n\n" + table +
              "\n![split](perf/scaling_split.svg)\n![parts](perf/scaling_parts.svg)\n![tail](perf/scaling_tail.svg)\n"
              "![iterations](perf/scaling_iterations.svg)\n\n");
  return report.Finish() ? 0 : 1;
}

}  // namespace fabric::bench
