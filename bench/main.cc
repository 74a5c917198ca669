// fabric-bench: performance, error against run time, stability and scene trimming of the
// cloth solver, written as CSV, SVG and Markdown (see bench/run_all.sh).
#include <cstdio>
#include <cstring>

#include "modes.h"
#include "report.h"
#include "scenes.h"

namespace {

const char* const kUsage =
    "fabric-bench MODE [options]    benchmarks of the fabrichand cloth solver\n"
    "\n"
    "modes:\n"
    "  scaling     step time against grid size, split into update / PCG / rest (paper fig. 9)\n"
    "  peers       the hang scene through Bullet, MuJoCo and this solver, side by side\n"
    "  accuracy    error against wall time per simulated second (catenary, dynamic cloth,\n"
    "              heavy elastica, fingertip press and stroke)\n"
    "  stability   stiff and extreme cases: stable or not, energy growth, non-finite numbers\n"
    "  trimming    step time with and without bending, viscosity and fingers\n"
    "  work        memory per vertex and flops per step against the paper's cost model\n"
    "  solve       the cost of one PCG iteration and of the solve's fixed part (warm caches)\n"
    "\n"
    "common options:\n"
    "  --quick          short smoke configuration\n"
    "  --full           add the slow configurations (128² peers)\n"
    "  --out DIR        results folder (default bench-out)\n"
    "  --steps N        timed steps per configuration (mode default otherwise)\n"
    "  --size N         one grid size only (scaling, work; solve: its grid)\n"
    "  --threads N      solver threads, 1 or 2 (scaling, stability; 2: the step split over a\n"
    "                   second core, the SSOR sweeping the cloth's two halves at once)\n"
    "  --tolerance T    PCG relative tolerance of the timing scenes (default 1e-3)\n"
    "  --max-iterations N\n"
    "                   scaling, stability: the PCG's iterations a step at most (default 100);\n"
    "                   a real-time cap, whose cost to the finger force `accuracy` measures\n"
    "  --peers-dir DIR  prebuilt peer programs (peers mode)\n"
    "  --no-progress    no progress bar on stderr\n"
    "  --per-step       scaling: each timed step's time, PCG iterations and contact events\n"
    "                   in scaling_steps_N.csv\n"
    "  --double-sweeps  every scene's SSOR sweeps in double precision (by default they are\n"
    "                   single where the scene allows: solver.single_precision_sweeps)\n"
    "  -h, --help       this text; `fabric-bench MODE --help` for one mode\n";

}  // namespace

int main(int argc, char** argv) {
  using namespace fabric::bench;
  auto options = ParseOptions(argc, argv);
  if (!options) {
    std::fprintf(stderr, "fabric-bench: %s\n", options.error().c_str());
    return 2;
  }
  SetDoubleSweeps(options->double_sweeps);
  struct ModeEntry {
    const char* name;
    int (*run)(const BenchOptions&, const std::string&);
    const char* help;
  };
  const ModeEntry modes[] = {{"scaling", RunScaling, kScalingHelp},
                             {"peers", RunPeers, kPeersHelp},
                             {"accuracy", RunAccuracy, kAccuracyHelp},
                             {"stability", RunStability, kStabilityHelp},
                             {"trimming", RunTrimming, kTrimmingHelp},
                             {"work", RunWork, kWorkHelp},
                             {"solve", RunSolve, kSolveHelp}};
  if (options->mode.empty()) {
    std::fputs(kUsage, options->help ? stdout : stderr);
    return options->help ? 0 : 2;
  }
  for (const ModeEntry& m : modes) {
    if (options->mode != m.name) continue;
    if (options->help) {
      std::fputs(m.help, stdout);
      return 0;
    }
    return m.run(*options, CommandLine(argc, argv));
  }
  std::fprintf(stderr, "fabric-bench: unknown mode %s\n\n%s", options->mode.c_str(), kUsage);
  return 2;
}
