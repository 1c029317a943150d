#include "bench/io/stop_signals.h"

#include <unistd.h>

#include <csignal>

namespace stobench {
namespace {

std::atomic<bool> stop_requested{false};
std::atomic<int> first_signal{0};

extern "C" void on_stop_signal(int signal) {
  int none = 0;
  if (!first_signal.compare_exchange_strong(none, signal)) ::_exit(128 + signal);
  stop_requested = true;
}

}  // namespace

StopSignals::StopSignals() {
  stop_requested = false;
  first_signal = 0;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

StopSignals::~StopSignals() {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

const std::atomic<bool>* StopSignals::requested() const { return &stop_requested; }

int StopSignals::received() const { return first_signal.load(); }

}  // namespace stobench
