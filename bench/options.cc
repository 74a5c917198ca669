#include "options.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>

#include "run.h"  // fabric::tools::Percentile

namespace fabric::bench {
Status ApplyThreads(sim::SolverOptions& solver, int threads) {
  solver.threads = threads;
  std::string error;
  if (!solver.IsValid(&error)) return Error{"--threads " + std::to_string(threads) + ": " + error};
  return Status::Ok();
}

Result<BenchOptions> ParseOptions(int argc, char** argv) {
  BenchOptions o;
  std::vector<std::string> args(argv + 1, argv + argc);
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> Result<std::string> {
      if (i + 1 >= args.size()) return Error{a + " needs a value"};
      return args[++i];
    };
    auto number = [&](double* out) -> Status {
      auto v = value();
      if (!v) return Error{v.error()};
      char* end = nullptr;
      *out = std::strtod(v->c_str(), &end);
      if (end == v->c_str() || *end != '\0' || !std::isfinite(*out)) return Error{a + ": not a number: " + *v};
      return Status::Ok();
    };
    if (a == "--help" || a == "-h") {
      o.help = true;
    } else if (a == "--quick") {
      o.quick = true;
    } else if (a == "--full") {
      o.full = true;
    } else if (a == "--no-progress") {
      o.progress = false;
    } else if (a == "--per-step") {
      o.per_step = true;
    } else if (a == "--double-sweeps") {
      o.double_sweeps = true;
    } else if (a == "--out" || a == "--peers-dir" || a == "--peers-src") {
      auto v = value();
      if (!v) return Error{v.error()};
      (a == "--out" ? o.out : a == "--peers-dir" ? o.peers_dir : o.peers_src) = *v;
    } else if (a == "--threads" || a == "--steps" || a == "--tolerance" || a == "--size" ||
               a == "--max-iterations") {
      double v = 0;
      if (Status s = number(&v); !s) return Error{s.error()};
      if (a == "--tolerance") {
        if (!(v > 0 && v < 1)) return Error{"--tolerance must lie in (0, 1)"};
        o.tolerance = v;
      } else if (v < 1 || v != std::floor(v) || v > 1e9) {
        return Error{a + " must be a positive integer"};
      } else if (a == "--threads") {
        o.threads = static_cast<int>(v);
      } else if (a == "--max-iterations") {
        if (v > 100000) return Error{"--max-iterations must lie in [1, 100000]"};
        o.max_iterations = static_cast<int>(v);
      } else if (a == "--size") {
        if (v < 3 || v > 1024) return Error{"--size must lie in [3, 1024]"};
        o.size = static_cast<int>(v);
      } else {
        o.steps = static_cast<long>(v);
      }
    } else if (!a.empty() && a[0] == '-') {
      return Error{"unknown option " + a + " (see fabric-bench --help)"};
    } else if (o.mode.empty()) {
      o.mode = a;
    } else {
      return Error{"unexpected argument " + a};
    }
  }
  return o;
}

TimeStats Summarise(const std::vector<double>& samples) {
  TimeStats t;
  t.samples = static_cast<long>(samples.size());
  if (samples.empty()) return t;
  t.median = tools::Percentile(samples, 50);
  t.p99 = tools::Percentile(samples, 99);
  t.p999 = tools::Percentile(samples, 99.9);
  t.mean = std::accumulate(samples.begin(), samples.end(), 0.0) / static_cast<double>(samples.size());
  t.max = *std::max_element(samples.begin(), samples.end());
  return t;
}

Status MakeDirs(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) return Error{"cannot create " + path + ": " + ec.message()};
  return Status::Ok();
}

std::string MachineName() {
  std::ifstream cpu("/proc/cpuinfo");
  std::string line, model = "unknown CPU";
  while (std::getline(cpu, line)) {
    if (line.rfind("model name", 0) == 0) {
      const size_t colon = line.find(':');
      if (colon != std::string::npos) model = line.substr(colon + 2);
      break;
    }
  }
  const long cores = sysconf(_SC_NPROCESSORS_ONLN);
  return model + " (" + std::to_string(cores) + " online cores)";
}

std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string Micros(double us) {
  if (!std::isfinite(us)) return "n/a";
  if (us >= 1000.0) return Fixed(us / 1000.0, us >= 10000.0 ? 1 : 2) + " ms";
  return Fixed(us, us >= 100.0 ? 0 : 1) + " µs";
}

}  // namespace fabric::bench
