// peers: the hang scene through Bullet's implicit deformable solver, MuJoCo's grid composite
// and this solver, in one run on one machine. The peer programs live in ../shared/peers and
// print one key=value line per run; they need Debian's libbullet-dev and libmujoco-dev. A
// peer that cannot be built or run is reported as such, never replaced by a figure.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "fabric/sim/state.h"
#include "modes.h"
#include "progress.h"
#include "report.h"
#include "scenes.h"
#include "timed_run.h"

namespace fabric::bench {

const char* const kPeersHelp =
    "fabric-bench peers [--quick] [--full] [--steps N] [--tolerance T] [--peers-dir DIR]\n"
    "                   [--peers-src DIR] [--out DIR]\n"
    "  The hang scene (0.20 x 0.20 m, N x N, top edge pinned, 0.2 kg/m², gravity 9.81, dt 1 ms) at\n"
    "  N = 16, 32, 64 (--full: also 128; --quick: 16 and 32 with 100 steps) through\n"
    "    Bullet 3.24 impl-cg (float), Bullet impl-cg (double, N <= 32), MuJoCo 2.2.2 grid/CG\n"
    "  and this solver (the paper's membrane and bending, PCG tolerance T, default 1e-3), each\n"
    "  step timed alone; median, p99, ratio to ours and each solver's sag (drop of the\n"
    "  bottom-edge midpoint).\n"
    "  The peers are built from --peers-src (default ../shared/peers) with their build.sh, in\n"
    "  $TMPDIR/fabric-bench-peers, unless --peers-dir holds prebuilt bt_cloth, bt_cloth_f64, mj_cloth.\n"
    "  Missing packages (apt-get install libbullet-dev libmujoco-dev): those peers are skipped.\n"
    "  Default 1000 timed steps after 100 warm-up steps. Writes peers.csv, peers.svg, peers.md.\n";

namespace {

struct PeerRun {
  bool ran = false;
  std::string message;  // why not, or the program's failure line
  std::map<std::string, std::string> values;
  double Get(const std::string& key) const {
    auto it = values.find(key);
    return it == values.end() ? std::nan("") : std::strtod(it->second.c_str(), nullptr);
  }
};

// runs a command, returns its stdout and exit status
std::string Capture(const std::string& cmd, int* status) {
  std::string out;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) {
    *status = -1;
    return out;
  }
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
  const int rc = pclose(pipe);
  *status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  return out;
}

PeerRun RunPeer(const std::string& program, const std::string& args) {
  PeerRun r;
  if (!std::filesystem::exists(program)) {
    r.message = "not built";
    return r;
  }
  int status = 0;
  const std::string out = Capture("'" + program + "' " + args + " 2>/dev/null", &status);
  std::istringstream lines(out);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind("peer=", 0) != 0) continue;
    std::istringstream fields(line);
    std::string kv;
    while (fields >> kv) {
      const size_t eq = kv.find('=');
      if (eq != std::string::npos) r.values[kv.substr(0, eq)] = kv.substr(eq + 1);
    }
    if (line.find("ERROR") != std::string::npos) r.message = line;
  }
  r.ran = status == 0 && r.values.count("median_us") > 0;
  if (!r.ran && r.message.empty()) r.message = "exit status " + std::to_string(status);
  return r;
}

// builds one peer with its own build.sh in a scratch copy; returns "" or why it failed
std::string BuildPeer(const std::string& src, const std::string& scratch, const std::string& name) {
  std::error_code ec;
  std::filesystem::create_directories(scratch + "/" + name, ec);
  std::filesystem::copy(src + "/" + name, scratch + "/" + name,
                        std::filesystem::copy_options::overwrite_existing | std::filesystem::copy_options::recursive, ec);
  if (ec) return "cannot copy " + src + "/" + name + ": " + ec.message();
  int status = 0;
  const std::string log = Capture("sh '" + scratch + "/" + name + "/build.sh' 2>&1", &status);
  if (status != 0) {
    const std::string pkg = name == "bullet" ? "libbullet-dev" : "libmujoco-dev";
    return "build failed (is " + pkg + " installed? apt-get install " + pkg + "): " + log.substr(0, 300);
  }
  return "";
}

}  // namespace

int RunPeers(const BenchOptions& options, const std::string& command) {
  std::vector<int> sizes = options.quick ? std::vector<int>{16, 32} : std::vector<int>{16, 32, 64};
  if (options.full) sizes.push_back(128);
  const long steps = options.steps > 0 ? options.steps : options.quick ? 100 : 1000;
  const long warmup = options.quick ? 20 : 100;
  Report report(options, "peers", command);

  // the peer programs
  std::string dir = options.peers_dir;
  std::string notes;
  if (dir.empty()) {
    // a scratch folder outside the results, so no binary lands in docs/perf
    dir = (std::filesystem::temp_directory_path() / "fabric-bench-peers").string();
    for (const char* name : {"bullet", "mujoco"}) {
      const std::string why = BuildPeer(options.peers_src, dir, name);
      if (!why.empty()) {
        notes += std::string("- ") + name + ": " + why + "\n";
        std::fprintf(stderr, "peers: %s: %s\n", name, why.c_str());
      }
    }
  }
  auto program = [&](const std::string& sub, const std::string& name) {
    const std::string nested = dir + "/" + sub + "/" + name;
    return std::filesystem::exists(nested) ? nested : dir + "/" + name;
  };
  struct Peer {
    std::string label, program, args;
    int max_n;
  };
  const std::vector<Peer> peers = {
      {"Bullet impl-cg (float)", program("bullet", "bt_cloth"), "--solver impl-cg --scene hang", 128},
      {"Bullet impl-cg (double)", program("bullet", "bt_cloth_f64"), "--solver impl-cg --scene hang", 32},
      {"MuJoCo grid, CG", program("mujoco", "mj_cloth"), "--type grid --solver CG --scene hang", 128},
  };

  CsvWriter csv({"solver", "N", "vertices", "ran", "timed_steps", "median_us", "p99_us", "sag_mm", "finite",
                 "ratio_to_fabrichand", "note"});
  std::vector<Series> lines(peers.size() + 1);
  lines[0] = NamedSeries("fabrichand (PCG " + CsvNumber(options.tolerance) + ")");
  for (size_t p = 0; p < peers.size(); ++p) lines[p + 1] = NamedSeries(peers[p].label);
  std::string table = "| N | solver | median | p99 | ratio (peer / ours) | sag (mm) | finite |\n|---|---|---|---|---|---|---|\n";
  Progress bar("peers", static_cast<long>(sizes.size() * (peers.size() + 1)), options.progress);
  long done = 0;
  for (int n : sizes) {
    // ours
    bar.SetLabel("fabrichand " + std::to_string(n) + "²");
    bar.Update(done++);
    auto model = Build(HangScene(n, options.tolerance));
    if (!model) {
      std::fprintf(stderr, "error: %s\n", model.error().c_str());
      return 1;
    }
    sim::State state = sim::MakeState(*model);
    const StepTimes t = TimeSteps(*model, state, warmup, steps, {});
    const TimeStats ours = Summarise(t.step_us), ours_it = Summarise(t.iterations);
    double sag = 0.0;
    const int mids[2] = {(n - 1) / 2, n / 2};  // the bottom (y-) edge's middle vertex or pair
    for (int i : mids) sag += 0.5 * (model->rest_positions[i].y() - state.x[3 * i + 1]);
    const bool finite = state.x.allFinite();
    csv.Row({"fabrichand", std::to_string(n), std::to_string(n * n), "yes", std::to_string(ours.samples),
             CsvNumber(ours.median), CsvNumber(ours.p99), CsvNumber(1e3 * sag), finite ? "yes" : "no", "1",
             "membrane 500/400/40 N/m, Poisson 0.3, bending 1.5e-5/1.2e-5 N·m; PCG iterations mean " +
                 Fixed(ours_it.mean, 1) + ", not converged " + std::to_string(t.not_converged) +
                 (t.energy_corrected > 0 ? ", energy corrected " + std::to_string(t.energy_corrected) : "")});
    table += "| " + std::to_string(n) + " | fabrichand (PCG it. " + Fixed(ours_it.mean, 1) + ") | " + Micros(ours.median) + " | " + Micros(ours.p99) +
             " | 1 | " + Fixed(1e3 * sag, 4) + " | " + (finite ? "yes" : "no") + " |\n";
    lines[0].x.push_back(n * n), lines[0].y.push_back(ours.median);
    // the peers, one process at a time
    for (size_t p = 0; p < peers.size(); ++p) {
      const Peer& peer = peers[p];
      bar.SetLabel(peer.label + " " + std::to_string(n) + "²");
      bar.Update(done++);
      if (n > peer.max_n) continue;
      const PeerRun r = RunPeer(peer.program, peer.args + " --N " + std::to_string(n) + " --steps " +
                                                  std::to_string(steps) + " --warmup " + std::to_string(warmup) +
                                                  " --maxwall 60");
      const double med = r.Get("median_us");
      const double ratio = r.ran ? med / ours.median : std::nan("");
      csv.Row({peer.label, std::to_string(n), std::to_string(n * n), r.ran ? "yes" : "no",
               r.values.count("steps_timed") ? r.values.at("steps_timed") : "0", CsvNumber(med),
               CsvNumber(r.Get("p99_us")), CsvNumber(r.Get("sag_mm")),
               r.values.count("finite") ? r.values.at("finite") : "", CsvNumber(ratio), r.message});
      if (r.ran) {
        table += "| " + std::to_string(n) + " | " + peer.label + " | " + Micros(med) + " | " + Micros(r.Get("p99_us")) +
                 " | " + Fixed(ratio, 1) + " | " + Fixed(r.Get("sag_mm"), 4) + " | " + r.values.at("finite") + " |\n";
        lines[p + 1].x.push_back(n * n), lines[p + 1].y.push_back(med);
      } else {
        table += "| " + std::to_string(n) + " | " + peer.label + " | did not run: " + r.message + " | | | | |\n";
      }
    }
  }
  bar.Finish();
  report.Csv("peers.csv", csv);
  LinePlot plot;
  plot.title = "Hang scene, dt 1 ms: median step time, side by side";
  plot.x_label = "vertices";
  plot.y_label = "median wall time per step (µs)";
  plot.log_x = plot.log_y = true;
  plot.series = lines;
  plot.lines = {{true, 1000.0, "1 ms (1 kHz)"}};
  report.Svg("peers.svg", RenderLinePlot(plot));
  const double sag_membrane = 0.2 * 9.81 * 0.2 * 0.2 / (2 * 400.0);
  report.Text("Hang scene: 0.20 x 0.20 m, N x N vertices, top edge pinned, 0.2 kg/m², gravity 9.81 m/s², dt 1 ms, "
              "starting flat; " + std::to_string(steps) + " timed steps after " + std::to_string(warmup) +
              " warm-up steps, each timed alone, one process at a time, single thread. Ours: the sheet in z = 0, "
              "gravity -y, the y+ edge pinned; the paper's membrane (weft 400 N/m along the hanging direction) and "
              "bending, no viscosity, PCG tolerance " + CsvNumber(options.tolerance) + ". The solvers' stiffness models differ (Bullet: mass-spring "
              "links of 100 N/m plus bending links; MuJoCo: soft tendon constraints), so the sag is stated beside "
              "each time: it is the drop of the bottom-edge midpoint at the end of the run (a membrane of "
              "Eh = 400 N/m sags about ρ g L² / (2 Eh) = " + Fixed(1e3 * sag_membrane, 3) + " mm).\n\n" +
              (notes.empty() ? "" : "Peers not available in this run:\n" + notes + "\n") + table +
              "\n![peers](perf/peers.svg)\n\n");
  return report.Finish() ? 0 : 1;
}

}  // namespace fabric::bench
