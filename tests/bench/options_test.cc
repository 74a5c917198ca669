#include "options.h"

#include <gtest/gtest.h>

namespace fabric::bench {
namespace {

Result<BenchOptions> Parse(std::vector<std::string> args) {
  args.insert(args.begin(), "fabric-bench");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  return ParseOptions(static_cast<int>(argv.size()), argv.data());
}

TEST(Options, ParsesModeAndValues) {
  auto o = Parse({"scaling", "--quick", "--out", "x", "--steps", "20", "--size", "32", "--tolerance", "1e-5",
                  "--max-iterations", "16"});
  ASSERT_TRUE(o.ok()) << o.error();
  EXPECT_EQ(o->mode, "scaling");
  EXPECT_TRUE(o->quick);
  EXPECT_EQ(o->out, "x");
  EXPECT_EQ(o->steps, 20);
  EXPECT_EQ(o->size, 32);
  EXPECT_DOUBLE_EQ(o->tolerance, 1e-5);
  EXPECT_EQ(o->max_iterations, 16);
  EXPECT_EQ(Parse({"scaling"})->max_iterations, 100);  // figure8-press.json's
}

TEST(Options, RejectsBadInput) {
  for (const auto& args : std::vector<std::vector<std::string>>{{"scaling", "--steps"},
                                                                {"scaling", "--steps", "-3"},
                                                                {"scaling", "--steps", "2.5"},
                                                                {"scaling", "--tolerance", "2"},
                                                                {"scaling", "--tolerance", "nan"},
                                                                {"scaling", "--size", "1"},
                                                                {"scaling", "--max-iterations", "0"},
                                                                {"scaling", "--max-iterations", "1e6"},
                                                                {"scaling", "--bogus"},
                                                                {"scaling", "peers"}}) {
    EXPECT_FALSE(Parse(args).ok()) << args.back();
  }
}

TEST(Options, ThreadsAreOneOrTwo) {
  sim::SolverOptions solver;
  EXPECT_TRUE(ApplyThreads(solver, 1).ok());
  EXPECT_TRUE(ApplyThreads(solver, 2).ok());
  EXPECT_EQ(solver.threads, 2);
  EXPECT_FALSE(ApplyThreads(solver, 3).ok());
}

}  // namespace
}  // namespace fabric::bench
