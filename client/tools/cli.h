// A small command-line parser for the client programs: "--name VALUE" options and "--flag"
// switches, each documented once, so --help and the errors come from the same table.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "fabric/common/result.h"

namespace fabric::client::cli {

struct OptionSpec {
  std::string name;   // without the dashes
  std::string value;  // value placeholder ("S", "FILE"); empty for a switch
  std::string help;   // one line, with the default
};

class Args {
 public:
  // Parses argv[first..]; fails on an unknown option, a missing value or a stray argument.
  static Result<Args> Parse(int argc, char** argv, int first, const std::vector<OptionSpec>& specs);

  bool Has(const std::string& name) const { return values_.count(name) > 0; }
  std::string String(const std::string& name, const std::string& fallback) const;
  Result<double> Number(const std::string& name, double fallback) const;
  Result<long> Integer(const std::string& name, long fallback) const;
  Result<Eigen::Vector3d> Vector(const std::string& name, const Eigen::Vector3d& fallback) const;

 private:
  std::map<std::string, std::string> values_;
};

std::string Usage(const std::string& synopsis, const std::string& description,
                  const std::vector<OptionSpec>& specs);

}  // namespace fabric::client::cli
