#pragma once
// SIGINT and SIGTERM ask a long run to stop. The handler only records the signal; the particle
// engines look at it between slices of work and end early with the samples so far, and the
// command line writes what it has, says how to resume and exits with 128 + the signal.
#include <exception>

namespace roughgas {

// What an ensemble whose realizations a signal cut short throws: its means would mix whole and
// partial runs, so nothing is made of them.
struct StopRequested : std::exception {
  explicit StopRequested(int sig) : signal(sig) {}
  const char* what() const noexcept override { return "stopped by a signal"; }
  int signal;
};

// Throws StopRequested if a signal asked to stop.
void throw_if_stop_requested();

// Installs the handlers of SIGINT and SIGTERM.
void install_stop_handlers();

// The signal that asked to stop (SIGINT, SIGTERM), or 0.
int stop_signal();

// What the handler does, for tests; clear_stop() forgets a request.
void request_stop(int signal);
void clear_stop();

}  // namespace roughgas
