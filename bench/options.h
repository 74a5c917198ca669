// Command-line options shared by every fabric-bench mode, and small helpers they all use.
#pragma once

#include <string>
#include <vector>

#include "fabric/common/result.h"
#include "fabric/sim/scene.h"

namespace fabric::bench {

struct BenchOptions {
  std::string mode;
  bool quick = false;      // short smoke configuration
  bool full = false;       // add the largest (slow) configurations
  bool progress = true;    // progress bar on stderr
  bool per_step = false;   // scaling: every timed step in scaling_steps_N.csv
  bool help = false;
  std::string out = "bench-out";  // results folder (CSV, SVG, a Markdown fragment per mode)
  int threads = 1;         // solver threads (2: the step split over a second core, the SSOR sweeping two halves)
  double tolerance = 1e-3;  // PCG relative tolerance of the timing scenes (figure8-press.json's)
  int max_iterations = 100;  // PCG iterations a step at most in the timing scenes (figure8-press.json's)
  bool double_sweeps = false;  // every scene's SSOR sweeps in double precision (solver.single_precision_sweeps off)
  long steps = 0;          // timed steps per configuration; 0: the mode's default
  int size = 0;            // one grid size only (scaling, work); 0: the mode's sizes
  std::string peers_dir;   // prebuilt peer programs (bt_cloth, mj_cloth); empty: build them
  std::string peers_src = "../shared/peers";  // the peers' sources and build scripts
};

Result<BenchOptions> ParseOptions(int argc, char** argv);

// Sets the solver's thread count (1 or 2; anything else fails with the solver's message).
Status ApplyThreads(sim::SolverOptions& solver, int threads);

struct TimeStats {
  long samples = 0;
  double median = 0, p99 = 0, p999 = 0, mean = 0, max = 0;  // same unit as the samples
};
TimeStats Summarise(const std::vector<double>& samples);

// Creates the folder (and parents). Fails with a message.
Status MakeDirs(const std::string& path);

// "AMD EPYC ... (2 cores)", from /proc/cpuinfo and the online processor count.
std::string MachineName();

// Text helpers for the Markdown fragments.
std::string Fixed(double v, int digits);
std::string Micros(double us);  // "412 µs" or "3.21 ms"

}  // namespace fabric::bench
