#include "core/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>

namespace roughgas {

Progress::Progress(std::string label, double end_time, bool enabled)
    : label_(std::move(label)),
      end_time_(end_time),
      enabled_(enabled && stderr_is_terminal()),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() {
  if (drew_) std::fputs("\n", stderr);
}

bool Progress::stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

void Progress::finish(double simulated_time, double work) {
  if (enabled_) draw(simulated_time, work, true);
}

void Progress::draw(double t, double work, bool final) {
  const auto now = std::chrono::steady_clock::now();
  if (!final && now - last_draw_ < std::chrono::milliseconds(250)) return;
  last_draw_ = now;
  const double wall = std::chrono::duration<double>(now - start_).count();
  const double fraction = end_time_ > 0 ? std::min(1.0, t / end_time_) : 1.0;
  const double eta = fraction > 0 ? wall * (1.0 - fraction) / fraction : 0.0;
  const int width = 30;
  const int filled = static_cast<int>(fraction * width);
  fmt::print(stderr, "\r{} [{}{}] t = {:.3g}/{:.3g} s  {:.3g}/s  ETA {:.0f} s   ", label_, std::string(filled, '#'),
             std::string(width - filled, ' '), t, end_time_, wall > 0 ? work / wall : 0.0, eta);
  std::fflush(stderr);
  drew_ = true;
}

}  // namespace roughgas
