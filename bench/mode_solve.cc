// solve: the cost of one PCG iteration, of the solve's fixed part (the right-hand side, the
// first residuals, the first sweeps) and of the preconditioner's build before it, from the same
// linear system built and solved again and again with warm caches. A step's time mixes the
// machine's drift with the work; these minimums over many repeats resolve a change of a few per
// cent when two builds are run one after the other (bench/README.md).
#include <algorithm>
#include <chrono>
#include <cstdio>

#include "fabric/sim/contact.h"
#include "fabric/sim/state.h"
#include "fabric/sim/step.h"
#include "modes.h"
#include "progress.h"
#include "report.h"
#include "scenes.h"
#include "system.h"  // sim's private PCG entry point, to solve the same system again

namespace fabric::bench {
namespace {

using Clock = std::chrono::steady_clock;

// The solve's iteration counts: the short run and the long one. The PCG's tolerance is set out of
// reach, so each runs to its cap; the long one stops earlier where its residual hits round-off
// (the report says which counts ran).
constexpr int kShort = 2, kLong = 12;
constexpr int kSolvesPerRound = 50;
constexpr long kSettleSteps = 300;  // the fingertip is in the cloth by then

}  // namespace

const char* const kSolveHelp =
    "fabric-bench solve [--size N] [--steps R] [--threads 1|2] [--quick] [--out DIR]\n"
    "  The figure-8 scene at N² vertices (default 32), stepped 300 times (the fingertip in the\n"
    "  cloth), then the next step's linear system solved again from the same warm start: R\n"
    "  rounds (default 30; --quick 5) of 50 solves capped at 2 and 50 capped at 12 iterations,\n"
    "  the PCG tolerance out of reach, and 50 builds of the preconditioner. The minimum over the\n"
    "  rounds of each gives the cost of one iteration (their difference over the iterations\n"
    "  between), of the fixed part (the right-hand side, the first residuals and sweeps) and of\n"
    "  the build (a step's solve runs it first). To compare two builds, run them one\n"
    "  after the other several times and compare the minimums. --threads 2: the two-thread\n"
    "  step's solve.\n"
    "  Writes solve.csv, solve.md.\n";

int RunSolve(const BenchOptions& options, const std::string& command) {
  ClothOptions co;
  co.n = options.size > 0 ? options.size : 32;
  co.tolerance = options.tolerance;
  sim::SceneSpec spec = PaperCloth(co);
  if (Status s = ApplyThreads(spec.solver, options.threads); !s) {
    std::fprintf(stderr, "error: %s\n", s.error().c_str());
    return 2;
  }
  auto model = Build(spec);
  if (!model) {
    std::fprintf(stderr, "error: %s\n", model.error().c_str());
    return 1;
  }
  const int rounds = static_cast<int>(options.steps > 0 ? options.steps : options.quick ? 5 : 30);
  sim::State state = sim::MakeState(*model);
  Progress bar("solve", kSettleSteps + rounds, options.progress);
  for (long k = 0; k < kSettleSteps; ++k) {
    sim::SetFingersFromPaths(*model, state);
    sim::Step(*model, state);
    if ((k & 15) == 0) bar.Update(k);
  }
  // the next step, keeping its warm start and starting velocity: Solve makes b from them
  Eigen::VectorXd warm(state.dv.size());
  sim::SetFingersFromPaths(*model, state);
  sim::PredictVelocityChange(*model, state, warm);
  const Eigen::VectorXd v0 = state.v;
  sim::Step(*model, state);
  sim::Model capped = *model;
  capped.solver.tolerance = 1e-300;  // out of reach: every solve runs to its cap

  const int caps[2] = {kShort, kLong};
  double best_us[2] = {1e300, 1e300}, build_us = 1e300;
  int ran[2] = {0, 0};
  for (int round = 0; round < rounds; ++round) {
    // the step's own build again (it reads the stiffness blocks, writes the sweeps' factors)
    const auto b0 = Clock::now();
    for (int s = 0; s < kSolvesPerRound; ++s) sim::internal::BuildPreconditioner(capped, state);
    const double build_round_us = std::chrono::duration<double, std::micro>(Clock::now() - b0).count();
    build_us = std::min(build_us, build_round_us / kSolvesPerRound);
    for (int c = 0; c < 2; ++c) {
      Clock::duration spent{};
      for (int s = 0; s < kSolvesPerRound; ++s) {
        state.dv = warm;
        state.v = v0;
        const auto t0 = Clock::now();
        ran[c] = sim::internal::SolvePcg(capped, state, caps[c]).iterations;
        spent += Clock::now() - t0;
      }
      best_us[c] = std::min(best_us[c], std::chrono::duration<double, std::micro>(spent).count() / kSolvesPerRound);
    }
    bar.Update(kSettleSteps + round);
  }
  bar.Finish();

  Report report(options, "solve", command);
  if (ran[1] <= ran[0]) {
    report.Text("The long solve stopped at " + std::to_string(ran[1]) + " iterations: no iteration cost to give.\n");
    report.Finish();
    return 1;
  }
  const double per_iteration = (best_us[1] - best_us[0]) / (ran[1] - ran[0]);
  const double fixed = best_us[0] - ran[0] * per_iteration;
  const double nv = model->num_vertices;
  CsvWriter csv({"n", "vertices", "rounds", "short_iterations", "short_min_us", "long_iterations", "long_min_us",
                 "iteration_us", "iteration_ns_per_vertex", "fixed_us", "threads", "build_us"});
  csv.Row({std::to_string(co.n), std::to_string(model->num_vertices), std::to_string(rounds), std::to_string(ran[0]),
           CsvNumber(best_us[0]), std::to_string(ran[1]), CsvNumber(best_us[1]), CsvNumber(per_iteration),
           CsvNumber(1000.0 * per_iteration / nv), CsvNumber(fixed), std::to_string(model->solver.threads),
           CsvNumber(build_us)});
  report.Csv("solve.csv", csv);
  report.Text("The figure-8 scene at " + std::to_string(co.n) + "² on " + std::to_string(model->solver.threads) +
              " solver thread(s), the linear system of step " +
              std::to_string(kSettleSteps + 1) + " solved again from its warm start, " + std::to_string(rounds) +
              " rounds of " + std::to_string(kSolvesPerRound) + " solves at each cap (minimum over the rounds):\n\n"
              "| solve | iterations | time |\n|---|---|---|\n"
              "| short | " + std::to_string(ran[0]) + " | " + Micros(best_us[0]) + " |\n"
              "| long | " + std::to_string(ran[1]) + " | " + Micros(best_us[1]) + " |\n\n"
              "One iteration: " + Micros(per_iteration) + " (" + Fixed(1000.0 * per_iteration / nv, 2) +
              " ns a vertex). The fixed part (b, the first residuals and forward sweeps): " + Micros(fixed) +
              ". The preconditioner's build, which a step's solve runs first: " + Micros(build_us) + ".\n");
  std::printf("%d², %d thread(s): iteration %.2f µs, fixed part %.1f µs (solves of %d and %d "
              "iterations: %.1f and %.1f µs), build %.1f µs\n",
              co.n, model->solver.threads, per_iteration, fixed, ran[0], ran[1], best_us[0], best_us[1], build_us);
  return report.Finish() ? 0 : 1;
}

}  // namespace fabric::bench
