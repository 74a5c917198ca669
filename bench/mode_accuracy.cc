#include "modes.h"
namespace fabric::bench {
const char* const kAccuracyHelp = "x";
int RunAccuracy(const BenchOptions&, const std::string&) { return 1; }
}
