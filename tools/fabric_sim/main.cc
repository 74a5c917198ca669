// fabric-sim: runs a cloth scene headless and reports what it did.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "fabric/scene/scene_json.h"
#include "fabric/sim/model.h"
#include "fabric/sim/state.h"
#include "fabric/sim/version.h"
#include "renumber.h"
#include "report.h"
#include "run.h"

namespace {

constexpr const char* kHelp = R"(fabric-sim — run a fabrichand cloth scene headless.

Usage:
  fabric-sim run SCENE.json (--steps N | --until-rest [--rest-speed V] [--max-steps N])
                 [--settle] [--output OUT.json] [--quiet]
  fabric-sim check SCENE.json
  fabric-sim renumber IN.obj OUT.obj [--warp X,Y,Z] [--map MAP.json]
  fabric-sim --help | --version

Commands:
  run     Compiles the scene (schemas/scene.schema.json), steps it with backward Euler and
          writes the result: final positions (scene vertex order), simulated time and steps,
          the model's components, PCG iteration statistics (mean, median, p99, p99.9, max),
          step time statistics (median, p99, max in microseconds), energies (kinetic,
          elastic, bending, gravitational, in J) and the pin reactions (the force each pin
          exerts on the cloth, total and per pinned vertex, in N), each finger's force (the
          force the cloth exerts on the fingertip, the one a user feels: final, over time, and
          the contacting vertices) and the balance pins + weight - fingers.
  check   Validates and compiles the scene, then prints its size and components.
  renumber
          Writes the OBJ mesh IN with its vertices numbered in rows along the warp (default
          1,0,0), the order the solver steps fastest: its SSOR sweeps, single-precision pairs
          and two-thread split are built for a grid numbered row by row, and a random
          numbering of the 32 x 32 figure-8 cloth took its step about 1.4 times as long. The
          triangles keep their order and orientation. --map writes MAP.json with old_of_new
          and new_of_old, to translate pinned vertex indices. `run` and `check` print a note
          where a scene's mesh is numbered far from that order.

Options:
  --steps N         Take exactly N time steps.
  --until-rest      Step until every vertex is slower than the rest speed for 50 steps.
  --rest-speed V    Rest speed for --until-rest in m/s (default 1e-4).
  --max-steps N     Give up on --until-rest after N steps (default 200000; exit status 3).
  --settle          First let the cloth come to rest with the fingers held at the start of
                    their paths (up to --max-steps steps), then start the clock: the run
                    measures interaction with a draped cloth, as a haptic session does.
  --output OUT.json Write the full result there (default: a summary on stdout only).
  --quiet           No progress lines on stderr.

Exit status: 0 done, 2 bad command line or bad scene, 3 did not reach rest, 4 a step was
rejected (non-finite or indefinite system; the state was kept and the run went on).
)";

int Usage(const std::string& message) {
  std::cerr << "fabric-sim: " << message << "\n(see fabric-sim --help)\n";
  return 2;
}

bool ParseLong(const std::string& text, long* out) {
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (end == text.c_str() || *end != '\0' || v <= 0) return false;
  *out = v;
  return true;
}

bool ParseDouble(const std::string& text, double* out) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !(v > 0.0) || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) return Usage("missing command");
  if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    std::cout << kHelp;
    return 0;
  }
  if (args[0] == "--version") {
    std::cout << "fabric-sim " << fabric::Version() << "\n";
    return 0;
  }
  const std::string command = args[0];
  if (command == "renumber") return fabric::tools::Renumber(std::vector<std::string>(args.begin() + 1, args.end()));
  if (command != "run" && command != "check") return Usage("unknown command '" + command + "'");
  if (args.size() < 2 || args[1].rfind("--", 0) == 0) return Usage("missing SCENE.json");
  const std::string scene_path = args[1];

  fabric::tools::RunOptions options;
  std::string output;
  bool quiet = false, have_steps = false, settle = false;
  for (size_t k = 2; k < args.size(); ++k) {
    const std::string& a = args[k];
    auto value = [&](const char* name) -> const std::string* {
      if (k + 1 >= args.size()) return nullptr;
      (void)name;
      return &args[++k];
    };
    if (a == "--steps") {
      const std::string* v = value("--steps");
      if (!v || !ParseLong(*v, &options.steps)) return Usage("--steps needs a positive integer");
      have_steps = true;
    } else if (a == "--until-rest") {
      options.until_rest = true;
    } else if (a == "--rest-speed") {
      const std::string* v = value("--rest-speed");
      if (!v || !ParseDouble(*v, &options.rest_speed)) return Usage("--rest-speed needs a positive speed in m/s");
    } else if (a == "--max-steps") {
      const std::string* v = value("--max-steps");
      if (!v || !ParseLong(*v, &options.max_steps)) return Usage("--max-steps needs a positive integer");
    } else if (a == "--output") {
      const std::string* v = value("--output");
      if (!v) return Usage("--output needs a file name");
      output = *v;
    } else if (a == "--quiet") {
      quiet = true;
    } else if (a == "--settle") {
      settle = true;
    } else {
      return Usage("unknown option '" + a + "'");
    }
  }
  if (command == "run" && have_steps == options.until_rest) {
    return Usage("run needs exactly one of --steps N and --until-rest");
  }

  auto spec = fabric::scene::LoadScene(scene_path);
  if (!spec) {
    std::cerr << "fabric-sim: " << spec.error() << "\n";
    return 2;
  }
  auto model = fabric::sim::Compile(*spec);
  if (!model) {
    std::cerr << "fabric-sim: " << scene_path << ": " << model.error() << "\n";
    return 2;
  }
  // (after Compile, which has validated the mesh)
  if (const auto hint = fabric::tools::NumberingHint(spec->mesh)) std::cerr << "fabric-sim: " << *hint << "\n";
  std::string components;
  for (const auto& c : model->components.Names()) components += (components.empty() ? "" : ", ") + c;
  std::cout << "scene " << scene_path << ": " << model->num_vertices << " vertices, "
            << model->num_triangles << " triangles, " << model->pinned.size() << " pinned; components: "
            << components << "\n";
  if (command == "check") return 0;

  fabric::sim::State state = fabric::sim::MakeState(*model);
  if (settle) {
    const long taken = fabric::tools::Settle(*model, state, options.rest_speed, options.max_steps);
    if (taken < 0) {
      std::cerr << "fabric-sim: the cloth did not come to rest within " << options.max_steps << " steps\n";
      return 3;
    }
    std::cout << "settled in " << taken << " steps\n";
  }
  const long planned = options.until_rest ? options.max_steps : options.steps;
  auto progress = [&](long done) {
    if (!quiet) {
      std::fprintf(stderr, "\r  step %ld%s%ld (t = %.3f s)", done, options.until_rest ? " of at most " : " / ",
                   planned, state.time);
      std::fflush(stderr);
    }
  };
  const auto summary = fabric::tools::RunScene(*model, state, options, progress);
  if (!quiet && summary.steps > 1000) std::fprintf(stderr, "\n");
  const nlohmann::json report = fabric::tools::BuildReport(scene_path, *model, state, summary);

  std::printf("ran %ld steps (%.4f s simulated)%s\n", summary.steps, state.time,
              options.until_rest ? (summary.reached_rest ? ", reached rest" : ", did NOT reach rest") : "");
  const nlohmann::json& pcg = report["pcg"];
  std::printf(
      "step time: median %.1f us, p99 %.1f us, max %.1f us; PCG iterations: mean %.2f, p99 %.0f, p99.9 %.0f, max %.0f\n",
      report["step_time_us"]["median"].get<double>(), report["step_time_us"]["p99"].get<double>(),
      report["step_time_us"]["max"].get<double>(), pcg["iterations_mean"].get<double>(),
      pcg["iterations_p99"].get<double>(), pcg["iterations_p999"].get<double>(), pcg["iterations_max"].get<double>());
  const auto& en = report["energies"];
  std::printf("energies (J): kinetic %.3e, elastic %.3e, bending %.3e, gravitational %.3e\n",
              en["kinetic"].get<double>(), en["elastic"].get<double>(), en["bending"].get<double>(),
              en["gravitational"].get<double>());
  if (!model->pinned.empty()) {
    const auto& pt = report["pins"]["total"];
    std::printf("pin reactions (N): total (%.6g, %.6g, %.6g)\n", pt[0].get<double>(), pt[1].get<double>(),
                pt[2].get<double>());
  }
  for (const auto& f : report["fingers"]) {
    std::printf("finger %s: force on the finger (%.6g, %.6g, %.6g) N, %zu vertices in contact\n",
                f["name"].get<std::string>().c_str(), f["force"][0].get<double>(), f["force"][1].get<double>(),
                f["force"][2].get<double>(), f["contacts"].size());
  }
  if (!model->pinned.empty() || !model->fingers.empty()) {
    std::printf("balance pins + weight - fingers: %.3g %% of the weight\n",
                100.0 * report["balance"]["relative"].get<double>());
  }
  if (summary.rejected > 0) std::printf("WARNING: %ld steps were rejected (see last_status)\n", summary.rejected);
  if (summary.energy_corrected > 0) {
    std::printf("WARNING: %ld steps had their energy corrected by the solver's energy guard (energy_growth)\n",
                summary.energy_corrected);
  }

  if (!output.empty()) {
    std::ofstream out(output);
    out << report.dump(1) << "\n";
    if (!out) {
      std::cerr << "fabric-sim: cannot write '" << output << "'\n";
      return 2;
    }
    std::printf("result written to %s\n", output.c_str());
  }
  if (summary.rejected > 0) return 4;
  if (options.until_rest && !summary.reached_rest) return 3;
  return 0;
}
