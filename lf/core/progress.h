// lf/core/progress.h — a progress reporter for long loops (used by apps, never inside the math).
//
// Mode kAuto draws a live bar when the stream is a terminal and writes a plain line every
// `plain_every_s` seconds otherwise; kSilent writes nothing. Shows count, rate and ETA and an
// optional caller-supplied suffix ("loss 0.123").
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "lf/core/timer.h"

namespace lf {

class Progress {
 public:
  enum class Mode { kAuto, kBar, kPlain, kSilent };

  Progress(int64_t total, std::string label, Mode mode = Mode::kAuto, std::FILE* stream = stderr,
           double plain_every_s = 5.0);
  ~Progress();

  /// Sets the number of finished units to `done` and redraws if due.
  void update(int64_t done, const std::string& suffix = "");
  /// Marks completion and ends the line.
  void finish(const std::string& suffix = "");

  /// "label 12/50 [#####.....] 24% 3.1 it/s eta 9s suffix" (no bar in plain mode). For tests.
  std::string render(int64_t done, double elapsed_s, const std::string& suffix, bool bar) const;

 private:
  int64_t total_;
  std::string label_;
  Mode mode_;
  std::FILE* stream_;
  double plain_every_s_;
  double last_plain_ = -1e9;
  bool finished_ = false;
  Timer timer_;
};

/// "1h02m", "3m05s", "12s".
std::string format_duration(double seconds);

}  // namespace lf
