#include "io/cli/interrupt.hpp"

#include <csignal>

namespace attain::cli {

namespace {

volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_signal(int signal) {
  g_signal = signal;  // all a handler may do; SA_RESETHAND restores the default for a second one
}

}  // namespace

void install_interrupt_handlers() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int interrupt_signal() noexcept { return g_signal; }

void clear_interrupt() noexcept { g_signal = 0; }

void request_stop(int signal) noexcept { g_signal = signal; }

const char* signal_name(int signal) noexcept {
  return signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : "a signal";
}

}  // namespace attain::cli
