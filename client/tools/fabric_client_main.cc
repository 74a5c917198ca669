// fabric-client: the program next to the hardware. `haptic` runs a headless haptic session
// against a device (or fabric-device-emulator) over UDP and writes the session record.
#include <csignal>
#include <cstdio>
#include <iostream>
#include <thread>

#include "cli.h"
#include "fabric/client/clock.h"
#include "fabric/client/haptic_loop.h"
#include "fabric/client/progress.h"
#include "fabric/client/recorder.h"
#include "fabric/client/udp_socket.h"
#include "fabric/scene/scene_json.h"

namespace {

using fabric::client::cli::OptionSpec;

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop.store(true); }

const std::vector<OptionSpec> kHapticOptions = {
    {"scene", "FILE", "scene JSON (schemas/scene.schema.json); its dt must be 0.001 s (required)"},
    {"device", "udp://HOST:PORT", "device controller address, IPv4 or localhost (required)"},
    {"duration", "S", "session length in seconds (required, > 0)"},
    {"record", "FILE", "write the session record (JSON, docs/haptic-session-record.md) here"},
    {"record-every", "N", "keep every N-th period in the record's samples (default 1)"},
    {"stiffness", "N/M", "virtual coupling stiffness k (default 200)"},
    {"damping", "NS/M", "virtual coupling damping b (default 0.2)"},
    {"proxy-mass", "KG", "mass of the proxy sphere (default 0.002)"},
    {"device-damping", "NS/M",
     "the device's physical damping, for the passivity check (default 0.5)"},
    {"max-force", "N", "clamp on each fingertip force sent (default 2)"},
    {"max-rate", "N/S", "largest change of a fingertip force per second (default 200)"},
    {"watchdog-ms", "MS", "device silence before the force ramps down (default 50)"},
    {"ramp-ms", "MS", "time of the ramp to zero force, and of the soft start (default 20)"},
    {"tactile-pitch-mm", "MM", "actuator pitch of the 5x6 arrays, >= 2.4 (default 2.5)"},
    {"finger-radius-mm", "MM", "radius of a fingertip the scene does not define (default 8)"},
    {"workspace-offset", "X,Y,Z",
     "added to device positions to get scene positions, m (default 0,0,0)"},
    {"max-iterations", "N",
     "real-time budget: cap on the PCG iterations of each of a step's solves (default: the scene's)"},
    {"solver-threads", "N", "threads of the solver's step, 1 or 2 (default: the scene's)"},
    {"progress-every", "S",
     "a progress line on stderr every S >= 0.1 seconds (default 5; 0: none)"},
    {"quiet", "", "print nothing but errors"},
    {"help", "", "show this help"},
};

int Fail(const std::string& message, int code) {
  std::cerr << "fabric-client: " << message << "\n";
  return code;
}

int Haptic(int argc, char** argv) {
  auto parsed = fabric::client::cli::Args::Parse(argc, argv, 2, kHapticOptions);
  const std::string synopsis =
      "fabric-client haptic --scene SCENE.json --device udp://HOST:PORT --duration S [--record "
      "OUT.json] [options]";
  const std::string description =
      "Runs a headless haptic session: a 1 kHz loop that reads the newest device packet, moves "
      "the\n"
      "proxy fingertips through the virtual coupling, steps the cloth, and sends each fingertip's\n"
      "clamped coupling force and its 5x6 tactile frame back to the device. The coupling's "
      "passivity\n"
      "(b_device > k T / 2 + |b|) is checked before the session starts. Prints a summary as JSON.";
  if (!parsed) return Fail(parsed.error(), 2);
  const auto& args = *parsed;
  if (args.Has("help")) {
    std::cout << fabric::client::cli::Usage(synopsis, description, kHapticOptions);
    return 0;
  }
  for (const char* required : {"scene", "device", "duration"}) {
    if (!args.Has(required))
      return Fail(std::string("--") + required + " is required (see --help)", 2);
  }
  auto duration = args.Number("duration", 0);
  if (!duration) return Fail(duration.error(), 2);
  if (!(*duration > 0 && *duration <= 86400)) return Fail("--duration must be in (0, 86400] s", 2);
  auto every = args.Integer("record-every", 1);
  if (!every || *every < 1) return Fail("--record-every must be a positive integer", 2);
  auto progress_every = args.Number("progress-every", 5);
  if (!progress_every) return Fail(progress_every.error(), 2);
  if (!(*progress_every == 0 || (*progress_every >= 0.1 && *progress_every <= 86400))) {
    return Fail("--progress-every must be 0 (none) or in [0.1, 86400] s", 2);
  }

  fabric::client::HapticOptions o;
  struct NumberOption {
    const char* name;
    double* target;
    double scale;
  };
  double watchdog_ms = o.guard.watchdog_timeout * 1e3, ramp_ms = o.guard.ramp_time * 1e3;
  double pitch_mm = o.tactile.pitch * 1e3, radius_mm = o.finger_radius * 1e3;
  for (const NumberOption& n :
       {NumberOption{"stiffness", &o.coupling.stiffness, 1},
        NumberOption{"damping", &o.coupling.damping, 1},
        NumberOption{"proxy-mass", &o.coupling.proxy_mass, 1},
        NumberOption{"device-damping", &o.coupling.device_damping, 1},
        NumberOption{"max-force", &o.guard.max_force, 1},
        NumberOption{"max-rate", &o.guard.max_rate, 1},
        NumberOption{"watchdog-ms", &watchdog_ms, 1}, NumberOption{"ramp-ms", &ramp_ms, 1},
        NumberOption{"tactile-pitch-mm", &pitch_mm, 1},
        NumberOption{"finger-radius-mm", &radius_mm, 1}}) {
    auto v = args.Number(n.name, *n.target);
    if (!v) return Fail(v.error(), 2);
    *n.target = *v * n.scale;
  }
  o.guard.watchdog_timeout = watchdog_ms * 1e-3;
  o.guard.ramp_time = ramp_ms * 1e-3;
  o.tactile.pitch = pitch_mm * 1e-3;
  o.finger_radius = radius_mm * 1e-3;
  auto offset = args.Vector("workspace-offset", o.workspace_offset);
  if (!offset) return Fail(offset.error(), 2);
  o.workspace_offset = *offset;
  auto iterations = args.Integer("max-iterations", 0);
  if (!iterations || *iterations < 0 || *iterations > 100000) {
    return Fail("--max-iterations must be an integer in 1..100000", 2);
  }
  o.max_solver_iterations = static_cast<int>(*iterations);
  auto threads = args.Integer("solver-threads", 0);
  if (!threads || *threads < 0 || *threads > 2) return Fail("--solver-threads must be 1 or 2", 2);
  o.solver_threads = static_cast<int>(*threads);

  const std::string scene_path = args.String("scene", "");
  auto scene = fabric::scene::LoadScene(scene_path);
  if (!scene) return Fail(scene.error(), 1);
  const std::string device = args.String("device", "");
  auto endpoint = fabric::client::ParseUdpUrl(device);
  if (!endpoint) return Fail(endpoint.error(), 2);
  auto socket = fabric::client::UdpSocket::Connect(*endpoint);
  if (!socket) return Fail(socket.error(), 1);

  fabric::client::SpscQueue<fabric::client::TickRecord> queue(1 << 14);
  auto loop =
      fabric::client::HapticLoop::Create(std::move(scene.value()), o, socket->get(), &queue);
  if (!loop) return Fail(loop.error(), 2);

  // the progress lines come from the recorder's thread, never from the loop's
  std::function<void(const fabric::client::TickRecord&)> observer;
  if (*progress_every > 0 && !args.Has("quiet")) {
    std::vector<std::string> ways = {"a coarser mesh"};
    if (o.max_solver_iterations == 0) ways.push_back("a cap on the PCG (--max-iterations)");
    // the threads the step runs on: the option's, or the scene's where the option kept it
    if ((*loop)->model().solver.threads != 2 && std::thread::hardware_concurrency() >= 2) {
      ways.push_back("two solver threads (--solver-threads 2)");
    }
    std::string remedies = ways[0];
    for (std::size_t k = 1; k < ways.size(); ++k) remedies += (k + 1 == ways.size() ? " or " : ", ") + ways[k];
    observer = [meter = fabric::client::ProgressMeter(o.period_ns, *progress_every, remedies)](
                   const fabric::client::TickRecord& r) mutable {
      if (auto line = meter.Add(r)) std::fputs(line->c_str(), stderr);
    };
  }
  fabric::client::Recorder recorder(&queue, static_cast<int>(*every), std::move(observer));
  recorder.Start();
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  const std::int64_t start = fabric::client::MonotonicNs();
  (*loop)->Run(*duration, g_stop);
  const double wall = static_cast<double>(fabric::client::MonotonicNs() - start) * 1e-9;
  recorder.Stop();

  fabric::client::SessionInfo info{scene_path, device, *duration, wall, static_cast<int>(*every)};
  if (args.Has("record")) {
    auto written = fabric::client::WriteJsonFile(
        args.String("record", ""),
        fabric::client::SessionRecordJson(info, **loop, recorder.records()));
    if (!written) return Fail(written.error(), 1);
  }
  if (!args.Has("quiet")) std::cout << fabric::client::SummaryJson(info, **loop).dump(2) << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string top =
      "usage: fabric-client COMMAND [options]\n\n"
      "commands:\n"
      "  haptic    run a headless haptic session against a device over UDP\n\n"
      "Run 'fabric-client COMMAND --help' for the options of a command.\n";
  if (argc < 2) {
    std::cerr << top;
    return 2;
  }
  const std::string command = argv[1];
  if (command == "--help" || command == "-h" || command == "help") {
    std::cout << top;
    return 0;
  }
  if (command == "haptic") return Haptic(argc, argv);
  std::cerr << "fabric-client: unknown command '" << command << "'\n\n" << top;
  return 2;
}
