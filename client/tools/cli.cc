#include "cli.h"

#include <cmath>
#include <sstream>

namespace fabric::client::cli {

Result<Args> Args::Parse(int argc, char** argv, int first, const std::vector<OptionSpec>& specs) {
  Args args;
  for (int i = first; i < argc; ++i) {
    std::string a = argv[i];
    if (a.rfind("--", 0) != 0) return Error{"unexpected argument '" + a + "' (see --help)"};
    std::string name = a.substr(2), value;
    const auto eq = name.find('=');
    const bool inline_value = eq != std::string::npos;
    if (inline_value) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    const OptionSpec* spec = nullptr;
    for (const auto& s : specs) {
      if (s.name == name) spec = &s;
    }
    if (!spec) return Error{"unknown option --" + name + " (see --help)"};
    if (spec->value.empty()) {
      if (inline_value) return Error{"--" + name + " takes no value"};
      value = "1";
    } else if (!inline_value) {
      if (i + 1 >= argc) return Error{"--" + name + " needs a value (" + spec->value + ")"};
      value = argv[++i];
    }
    args.values_[name] = value;
  }
  return args;
}

std::string Args::String(const std::string& name, const std::string& fallback) const {
  auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

Result<double> Args::Number(const std::string& name, double fallback) const {
  auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(it->second, &used);
  } catch (...) {
    used = 0;
  }
  if (used != it->second.size() || !std::isfinite(v)) {
    return Error{"--" + name + " '" + it->second + "' is not a finite number"};
  }
  return v;
}

Result<long> Args::Integer(const std::string& name, long fallback) const {
  auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  std::size_t used = 0;
  long v = 0;
  try {
    v = std::stol(it->second, &used);
  } catch (...) {
    used = 0;
  }
  if (used != it->second.size())
    return Error{"--" + name + " '" + it->second + "' is not an integer"};
  return v;
}

Result<Eigen::Vector3d> Args::Vector(const std::string& name,
                                     const Eigen::Vector3d& fallback) const {
  auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  std::stringstream s(it->second);
  Eigen::Vector3d v;
  std::string part;
  int n = 0;
  while (std::getline(s, part, ',')) {
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(part, &used);
    } catch (...) {
      used = 0;
    }
    if (n >= 3 || used != part.size() || part.empty() || !std::isfinite(x)) n = 99;
    if (n < 3) v[n] = x;
    ++n;
  }
  if (n != 3) return Error{"--" + name + " '" + it->second + "' must be three numbers X,Y,Z"};
  return v;
}

std::string Usage(const std::string& synopsis, const std::string& description,
                  const std::vector<OptionSpec>& specs) {
  std::ostringstream s;
  s << "usage: " << synopsis << "\n\n" << description << "\n\noptions:\n";
  for (const auto& o : specs) {
    std::string left = "  --" + o.name + (o.value.empty() ? "" : " " + o.value);
    if (left.size() < 28)
      left.resize(28, ' ');
    else
      left += "\n" + std::string(28, ' ');
    s << left << o.help << "\n";
  }
  return s.str();
}

}  // namespace fabric::client::cli
