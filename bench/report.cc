#include "report.h"

#include <cstdio>

namespace fabric::bench {

Report::Report(const BenchOptions& options, std::string mode, std::string command)
    : out_(options.out), mode_(std::move(mode)) {
  status_ = MakeDirs(out_);
  md_ = "Command: `" + command + "`  \nMachine: " + MachineName() + "\n\n";
}

Status Report::Csv(const std::string& name, const CsvWriter& csv) {
  Status s = csv.Save(out_ + "/" + name);
  if (s) std::fprintf(stderr, "wrote %s/%s\n", out_.c_str(), name.c_str());
  if (!s && status_) status_ = s;
  return s;
}

Status Report::Svg(const std::string& name, const std::string& svg) {
  Status s = SaveText(out_ + "/" + name, svg);
  if (s) std::fprintf(stderr, "wrote %s/%s\n", out_.c_str(), name.c_str());
  if (!s && status_) status_ = s;
  return s;
}

Status Report::Finish() {
  Status s = SaveText(out_ + "/" + mode_ + ".md", md_);
  if (!s && status_) status_ = s;
  if (!status_) std::fprintf(stderr, "error: %s\n", status_.error().c_str());
  return status_;
}

std::string CommandLine(int argc, char** argv) {
  std::string cmd = "fabric-bench";
  for (int i = 1; i < argc; ++i) {
    cmd += ' ';
    cmd += argv[i];
  }
  return cmd;
}

}  // namespace fabric::bench
