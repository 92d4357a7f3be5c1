#pragma once
// Progress of a long run on a terminal (simulated time, rate, ETA); silent when stderr is not
// a terminal so logs and CI output stay clean.
#include <chrono>
#include <string>

namespace roughgas {

class Progress {
 public:
  Progress(std::string label, double end_time, bool enabled);
  ~Progress();
  // `work` is the model's cumulative work counter (events, steps), shown as a rate.
  void update(double simulated_time, double work) {
    if (enabled_ && ++calls_ % 4096 == 0) draw(simulated_time, work, false);
  }
  void finish(double simulated_time, double work);
  static bool stderr_is_terminal();

 private:
  void draw(double simulated_time, double work, bool final);
  std::string label_;
  double end_time_;
  bool enabled_;
  unsigned long calls_ = 0;
  std::chrono::steady_clock::time_point start_, last_draw_;
  bool drew_ = false;
};

}  // namespace roughgas
