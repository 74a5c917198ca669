#include "progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace fabric::bench {

Progress::Progress(std::string label, long total, bool enabled)
    : label_(std::move(label)),
      total_(std::max(total, 1L)),
      enabled_(enabled),
      tty_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_ - std::chrono::seconds(1)) {}

Progress::~Progress() { Finish(); }

void Progress::SetLabel(std::string label) { label_ = std::move(label); }

void Progress::Update(long done) {
  if (!enabled_ || finished_) return;
  const auto now = std::chrono::steady_clock::now();
  if (tty_) {
    if (now - last_draw_ < std::chrono::milliseconds(100)) return;
  } else {
    const int tenth = static_cast<int>(10 * std::min(done, total_) / total_);
    if (tenth == last_tenth_) return;
    last_tenth_ = tenth;
  }
  last_draw_ = now;
  Draw(done);
}

void Progress::Draw(long done) {
  const int width = 30;
  const double f = std::clamp(static_cast<double>(done) / static_cast<double>(total_), 0.0, 1.0);
  const int fill = static_cast<int>(f * width);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::string bar(static_cast<size_t>(fill), '#');
  bar.append(static_cast<size_t>(width - fill), '.');
  std::fprintf(stderr, "%s[%s] %3.0f%% %6.1f s  %-40.40s%s", tty_ ? "\r" : "", bar.c_str(), 100 * f, elapsed,
               label_.c_str(), tty_ ? "" : "\n");
  std::fflush(stderr);
}

void Progress::Finish() {
  if (!enabled_ || finished_) return;
  Draw(total_);
  if (tty_) std::fputc('\n', stderr);
  finished_ = true;
}

}  // namespace fabric::bench
