#include "lf/core/progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace lf {

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  auto t = static_cast<int64_t>(std::llround(s));
  if (t >= 3600) return fmt::format("{}h{:02d}m", t / 3600, (t % 3600) / 60);
  if (t >= 60) return fmt::format("{}m{:02d}s", t / 60, t % 60);
  return fmt::format("{}s", t);
}

Progress::Progress(int64_t total, std::string label, Mode mode, std::FILE* stream, double plain_every_s)
    : total_(std::max<int64_t>(total, 1)), label_(std::move(label)), mode_(mode), stream_(stream),
      plain_every_s_(plain_every_s) {
  if (mode_ == Mode::kAuto) mode_ = isatty(fileno(stream_)) ? Mode::kBar : Mode::kPlain;
}

Progress::~Progress() {
  if (!finished_ && mode_ == Mode::kBar) std::fputc('\n', stream_);
}

std::string Progress::render(int64_t done, double elapsed, const std::string& suffix, bool bar) const {
  constexpr int kBarWidth = 24;
  double frac = std::clamp(static_cast<double>(done) / total_, 0.0, 1.0);
  double rate = elapsed > 0 ? done / elapsed : 0.0;
  double eta = rate > 0 ? (total_ - done) / rate : NAN;
  std::string b;
  if (bar) {
    int fill = static_cast<int>(frac * kBarWidth);
    b = " [" + std::string(fill, '#') + std::string(kBarWidth - fill, '.') + "]";
  }
  std::string rate_s = rate >= 1.0 || rate == 0.0 ? fmt::format("{:.1f} it/s", rate)
                                                  : fmt::format("{:.1f} s/it", 1.0 / rate);
  return fmt::format("{} {}/{}{} {:3d}% {} eta {}{}", label_, done, total_, b,
                     static_cast<int>(frac * 100), rate_s, format_duration(eta),
                     suffix.empty() ? "" : " " + suffix);
}

void Progress::update(int64_t done, const std::string& suffix) {
  if (mode_ == Mode::kSilent) return;
  double el = timer_.seconds();
  if (mode_ == Mode::kBar) {
    std::fprintf(stream_, "\r%s\x1b[K", render(done, el, suffix, true).c_str());
    std::fflush(stream_);
  } else if (el - last_plain_ >= plain_every_s_) {
    last_plain_ = el;
    std::fprintf(stream_, "%s\n", render(done, el, suffix, false).c_str());
    std::fflush(stream_);
  }
}

void Progress::finish(const std::string& suffix) {
  if (finished_) return;
  finished_ = true;
  if (mode_ == Mode::kSilent) return;
  double el = timer_.seconds();
  std::string line = render(total_, el, suffix, mode_ == Mode::kBar);
  line += fmt::format(" (done in {})", format_duration(el));
  if (mode_ == Mode::kBar)
    std::fprintf(stream_, "\r%s\x1b[K\n", line.c_str());
  else
    std::fprintf(stream_, "%s\n", line.c_str());
  std::fflush(stream_);
}

}  // namespace lf
