// work: memory per vertex and floating-point work per step against the paper's cost model
// (607 floats per vertex; C = 7940 Nv + 36 Nc + 156 Nv Ni + 36 Nc Ni flops per step), for the
// figure-8 scene. Instruction counts need a counter this machine may lack (no PMU in a VM):
// bench/run_all.sh runs this mode under callgrind, which counts the instructions inside
// sim::Step, and appends them to the report.
#include <cstdio>

#include "fabric/sim/contact.h"
#include "fabric/sim/state.h"
#include "fabric/sim/step.h"
#include "heap_usage.h"
#include "modes.h"
#include "progress.h"
#include "report.h"
#include "scenes.h"

// callgrind's client requests, when its header is installed: they do nothing outside valgrind
#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#define FABRIC_CALLGRIND_TOGGLE() CALLGRIND_TOGGLE_COLLECT
#else
#define FABRIC_CALLGRIND_TOGGLE() ((void)0)
#endif

namespace fabric::bench {

const char* const kWorkHelp =
    "fabric-bench work [--quick] [--steps N] [--tolerance T] [--out DIR]\n"
    "  For the figure-8 scene at 16², 32², 64² (--quick: 16²): heap bytes per vertex held by\n"
    "  the Model and State (glibc mallinfo2 over Compile + MakeState) against the paper's 607\n"
    "  floats, and the paper's flop model C = 7940 Nv + 36 Nc + 156 Nv Ni + 36 Nc Ni evaluated\n"
    "  with the measured PCG iterations Ni and constrained vertices Nc (pins + contacts), over N\n"
    "  steps (default 200) after the fingertip reaches the cloth (500 steps). Under callgrind\n"
    "  (valgrind --tool=callgrind --collect-atstart=no) exactly the Step calls of these N steps are\n"
    "  counted (client requests toggle collection); bench/run_all.sh does that per --size.\n"
    "  --size N: only that grid.\n"
    "  Writes work.csv, work.md.\n";

int RunWork(const BenchOptions& options, const std::string& command) {
  std::vector<int> sizes = options.quick ? std::vector<int>{16} : std::vector<int>{16, 32, 64};
  if (options.size > 0) sizes = {options.size};
  const long steps = options.steps > 0 ? options.steps : 200;
  const long warmup = 500;
  Report report(options, "work", command);
  CsvWriter csv({"n", "vertices", "heap_bytes_per_vertex", "paper_bytes_per_vertex_float", "steps",
                 "pcg_iterations_mean", "constrained_vertices_mean", "paper_model_flops_per_step"});
  std::string table = "| vertices | heap per vertex | paper (607 floats) | PCG iterations Ni | constrained Nc | "
                      "paper's C per step |\n|---|---|---|---|---|---|\n";
  Progress bar("work", static_cast<long>(sizes.size()) * (warmup + steps), options.progress);
  long done = 0;
  for (int n : sizes) {
    ClothOptions co;
    co.n = n;
    co.tolerance = options.tolerance;
    const sim::SceneSpec spec = PaperCloth(co);
    const long long heap0 = HeapBytesInUse();
    auto model = Build(spec);
    if (!model) {
      std::fprintf(stderr, "error: %s\n", model.error().c_str());
      return 1;
    }
    sim::State state = sim::MakeState(*model);
    const double bytes = static_cast<double>(HeapBytesInUse() - heap0) / model->num_vertices;
    double iterations = 0.0, constrained = 0.0;
    for (long k = 0; k < warmup + steps; ++k) {
      sim::SetFingersFromPaths(*model, state);
      if (k >= warmup) FABRIC_CALLGRIND_TOGGLE();
      sim::Step(*model, state);  // under callgrind, only the counted steps' calls are collected
      if (k >= warmup) FABRIC_CALLGRIND_TOGGLE();
      if (k >= warmup) {
        iterations += state.last_solve.iterations;
        long c = 0;
        for (sim::FilterKind f : state.filter) c += f != sim::FilterKind::kFree;
        constrained += static_cast<double>(c);
      }
      if ((k & 15) == 0) bar.Update(done + k);
    }
    done += warmup + steps;
    const double ni = iterations / steps, nc = constrained / steps, nv = model->num_vertices;
    const double flops = 7940 * nv + 36 * nc + 156 * nv * ni + 36 * nc * ni;
    csv.Row({std::to_string(n), std::to_string(model->num_vertices), CsvNumber(bytes), CsvNumber(607 * 4.0),
             std::to_string(steps), CsvNumber(ni), CsvNumber(nc), CsvNumber(flops)});
    table += "| " + std::to_string(n) + "² | " + Fixed(bytes, 0) + " B (" + Fixed(bytes / 8, 0) + " doubles) | 2428 B | " +
             Fixed(ni, 1) + " | " + Fixed(nc, 1) + " | " + Fixed(flops / 1e6, 2) + " Mflop |\n";
  }
  bar.Finish();
  report.Csv("work.csv", csv);
  report.Text("The figure-8 scene (as in scaling), PCG tolerance " + CsvNumber(options.tolerance) + ", " +
              std::to_string(steps) + " steps after " + std::to_string(warmup) +
              " untimed ones. Ni and Nc are this run's means; Nc counts every vertex whose PCG filter is not "
              "free (pins and contacts), which is our reading of the paper's constraint count.\n\n" + table + "\n");
  return report.Finish() ? 0 : 1;
}

}  // namespace fabric::bench
