#include "core/stop.hpp"

#include <csignal>

namespace roughgas {

namespace {
volatile std::sig_atomic_t g_stop_signal = 0;

void record_stop(int signal) { g_stop_signal = signal; }
}  // namespace

void install_stop_handlers() {
  std::signal(SIGINT, record_stop);
  std::signal(SIGTERM, record_stop);
}

int stop_signal() { return g_stop_signal; }

void throw_if_stop_requested() {
  if (const int signal = stop_signal(); signal != 0) throw StopRequested(signal);
}

void request_stop(int signal) { g_stop_signal = signal; }

void clear_stop() { g_stop_signal = 0; }

}  // namespace roughgas
