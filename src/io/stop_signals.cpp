#include "sph/io/stop_signals.hpp"

#include <signal.h>

#include <csignal>

namespace sph {
namespace {

volatile std::sig_atomic_t received = 0;

extern "C" void on_stop_signal(int signal_number) {
    received = signal_number;
}

}  // namespace

void catch_stop_signals() {
    struct sigaction action {};
    action.sa_handler = on_stop_signal;
    // SA_RESTART: a write or a wait under way goes on; the loop looks at the flag after the step.
    action.sa_flags = SA_RESETHAND | SA_RESTART;
    sigemptyset(&action.sa_mask);
    sigaction(SIGTERM, &action, nullptr);
    sigaction(SIGINT, &action, nullptr);
}

int stop_signal() {
    return received;
}

}  // namespace sph
