// fabric-device-emulator: a device controller in software. It binds a UDP port, waits for the
// host's first packet, then streams fingertip positions from a scripted hand and records the
// forces it receives.
#include <csignal>
#include <iostream>

#include "cli.h"
#include "fabric/client/device_emulator.h"
#include "fabric/client/recorder.h"
#include "fabric/client/udp_socket.h"

namespace {

using fabric::client::cli::OptionSpec;

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop.store(true); }

const std::vector<OptionSpec> kOptions = {
    {"port", "PORT", "UDP port to bind, 1..65535 (required)"},
    {"bind", "ADDR", "IPv4 address to bind (default 127.0.0.1)"},
    {"script", "NAME", "press | stroke-warp | stroke-weft | pinch | circle (required)"},
    {"duration", "S", "how long to run, s (required, > 0)"},
    {"record", "FILE", "write what was sent and received (JSON) here"},
    {"record-every", "N", "keep every N-th period in the record's samples (default 10)"},
    {"origin", "X,Y,Z",
     "touched point of the cloth's surface, device frame, m (default 0.06,0.06,-0.008,\n"
     "                            where examples/figure8-press.json settles)"},
    {"depth-mm", "MM", "how far the fingertip surface goes below the origin (default 6)"},
    {"travel-mm", "MM", "stroke amplitude and circle radius (default 30)"},
    {"finger-radius-mm", "MM", "fingertip radius the scripts plan with (default 8)"},
    {"hand-mass", "KG", "mass of the hand model per fingertip (default 0.05)"},
    {"hand-stiffness", "N/M", "hand's stiffness towards the script (default 300)"},
    {"hand-damping", "NS/M", "hand's damping (default 3)"},
    {"loss", "P", "probability a packet is lost (default 0)"},
    {"delay-ms", "MS", "constant one-way delay added to every packet (default 0)"},
    {"duplicate", "P", "probability a packet is sent twice (default 0)"},
    {"reorder", "P", "probability a packet is held back 3 ms, arriving stale (default 0)"},
    {"corrupt", "P",
     "probability a corrupted or stale poisoned packet is sent as well (default 0)"},
    {"seed", "N", "seed of the impairment generator (default 1)"},
    {"silent-after", "S", "stop sending at this time, to trip the host's watchdog (default never)"},
    {"silent-for", "S", "length of the silence, then resume (default: to the end)"},
    {"help", "", "show this help"},
};

int Fail(const std::string& message, int code) {
  std::cerr << "fabric-device-emulator: " << message << "\n";
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  auto parsed = fabric::client::cli::Args::Parse(argc, argv, 1, kOptions);
  if (!parsed) return Fail(parsed.error(), 2);
  const auto& args = *parsed;
  if (args.Has("help")) {
    std::cout << fabric::client::cli::Usage(
        "fabric-device-emulator --port PORT --script NAME --duration S [--record OUT.json] "
        "[options]",
        "Speaks the device side of the fabrichand UDP protocol (docs/device-protocol.md): binds "
        "PORT,\n"
        "learns the host from its first packet, then sends both fingertips' positions at 1 kHz "
        "from a\n"
        "scripted exploration played through a mass-spring-damper hand, which the host's forces "
        "push\n"
        "back. Loss, delay, duplication, reordering and corruption can be injected. Prints a "
        "summary.",
        kOptions);
    return 0;
  }
  for (const char* required : {"port", "script", "duration"}) {
    if (!args.Has(required))
      return Fail(std::string("--") + required + " is required (see --help)", 2);
  }
  fabric::client::EmulatorOptions o;
  auto script = fabric::client::ScriptFromString(args.String("script", ""));
  if (!script) return Fail(script.error(), 2);
  o.script = *script;
  auto port = args.Integer("port", 0);
  if (!port || *port < 1 || *port > 65535) return Fail("--port must be 1..65535", 2);
  auto duration = args.Number("duration", 0);
  if (!duration) return Fail(duration.error(), 2);
  if (!(*duration > 0 && *duration <= 86400)) return Fail("--duration must be in (0, 86400] s", 2);
  auto every = args.Integer("record-every", 10);
  if (!every || *every < 1) return Fail("--record-every must be a positive integer", 2);
  o.record_every = static_cast<int>(*every);
  auto origin = args.Vector("origin", o.script_options.origin);
  if (!origin) return Fail(origin.error(), 2);
  o.script_options.origin = *origin;
  auto seed = args.Integer("seed", 1);
  if (!seed || *seed < 0) return Fail("--seed must be a non-negative integer", 2);
  o.impairment.seed = static_cast<std::uint32_t>(*seed);
  struct NumberOption {
    const char* name;
    double* target;
    double scale;
  };
  for (const NumberOption& n :
       {NumberOption{"depth-mm", &o.script_options.depth, 1e-3},
        NumberOption{"travel-mm", &o.script_options.travel, 1e-3},
        NumberOption{"finger-radius-mm", &o.script_options.finger_radius, 1e-3},
        NumberOption{"hand-mass", &o.hand.mass, 1},
        NumberOption{"hand-stiffness", &o.hand.stiffness, 1},
        NumberOption{"hand-damping", &o.hand.damping, 1},
        NumberOption{"loss", &o.impairment.loss, 1},
        NumberOption{"delay-ms", &o.impairment.delay_s, 1e-3},
        NumberOption{"duplicate", &o.impairment.duplicate, 1},
        NumberOption{"reorder", &o.impairment.reorder, 1},
        NumberOption{"corrupt", &o.impairment.corrupt, 1},
        NumberOption{"silent-after", &o.silent_after_s, 1},
        NumberOption{"silent-for", &o.silent_for_s, 1}}) {
    auto v = args.Number(n.name, *n.target / n.scale);
    if (!v) return Fail(v.error(), 2);
    *n.target = *v * n.scale;
  }
  std::string error;
  if (!o.IsValid(&error)) return Fail(error, 2);

  auto socket = fabric::client::UdpSocket::Bind(
      {args.String("bind", "127.0.0.1"), static_cast<std::uint16_t>(*port)});
  if (!socket) return Fail(socket.error(), 1);
  fabric::client::DeviceEmulator emulator(o, socket->get());
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  emulator.Run(*duration, g_stop);

  nlohmann::json record = emulator.RecordJson();
  if (args.Has("record")) {
    auto written = fabric::client::WriteJsonFile(args.String("record", ""), record);
    if (!written) return Fail(written.error(), 1);
  }
  record.erase("samples");
  std::cout << record.dump(2) << "\n";
  return 0;
}
