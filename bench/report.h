// Writing a mode's results: CSV and SVG files plus a Markdown fragment that
// bench/run_all.sh gathers into docs/performance.md.
#pragma once

#include <string>

#include "csv.h"
#include "options.h"
#include "svg_plot.h"

namespace fabric::bench {

class Report {
 public:
  // `command` is the command line that reproduces the figures (stated in the fragment).
  Report(const BenchOptions& options, std::string mode, std::string command);

  Status Csv(const std::string& name, const CsvWriter& csv);  // out/name
  Status Svg(const std::string& name, const std::string& svg);
  // Markdown text appended to out/<mode>.md
  void Text(const std::string& markdown) { md_ += markdown; }
  Status Finish();  // writes the fragment; also prints the paths written

  const std::string& out() const { return out_; }

 private:
  std::string out_, mode_, md_;
  Status status_;
};

// "fabric-bench <mode> [--quick] ..." as it was run, for the fragment.
std::string CommandLine(int argc, char** argv);

}  // namespace fabric::bench
