// The fabric-bench modes. Each returns a process exit code (0: ran and wrote its results;
// a configuration that could not run is reported in its output, not hidden).
#pragma once

#include <string>

#include "options.h"

namespace fabric::bench {

int RunScaling(const BenchOptions& options, const std::string& command);
int RunPeers(const BenchOptions& options, const std::string& command);
int RunAccuracy(const BenchOptions& options, const std::string& command);
int RunStability(const BenchOptions& options, const std::string& command);
int RunTrimming(const BenchOptions& options, const std::string& command);
int RunWork(const BenchOptions& options, const std::string& command);
int RunSolve(const BenchOptions& options, const std::string& command);

extern const char* const kScalingHelp;
extern const char* const kPeersHelp;
extern const char* const kAccuracyHelp;
extern const char* const kStabilityHelp;
extern const char* const kTrimmingHelp;
extern const char* const kWorkHelp;
extern const char* const kSolveHelp;

}  // namespace fabric::bench
