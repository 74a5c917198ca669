// A progress bar on stderr for long benchmark runs: redrawn in place on a terminal, one line
// per tenth otherwise (so logs of scripted runs stay short).
#pragma once

#include <chrono>
#include <string>

namespace fabric::bench {

class Progress {
 public:
  Progress(std::string label, long total, bool enabled = true);
  ~Progress();
  void Update(long done);          // cheap: redraws at most every 100 ms
  void SetLabel(std::string label);  // what is running now (shown after the bar)
  void Finish();

 private:
  void Draw(long done);
  std::string label_;
  long total_;
  bool enabled_, tty_, finished_ = false;
  int last_tenth_ = -1;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace fabric::bench
