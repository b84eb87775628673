// SPDX-License-Identifier: Apache-2.0
// The async-signal-safe part of the interruption: a handler that stores the signal number.
#include "interrupt.hpp"

#include <csignal>

namespace tomp::cli {
namespace {

// Only a volatile sig_atomic_t may be written from a signal handler (C++ [support.signal]).
volatile std::sig_atomic_t received_signal = 0;

struct sigaction previous_int {};
struct sigaction previous_term {};

extern "C" void record_signal(int signal_number) { received_signal = signal_number; }

}  // namespace

InterruptGuard::InterruptGuard() {
  received_signal = 0;
  struct sigaction action {};
  action.sa_handler = record_signal;
  sigemptyset(&action.sa_mask);
  // SA_RESTART: a write or read that the signal interrupts resumes instead of failing with
  // EINTR, so the result and checkpoint files are written as if nothing had happened.
  action.sa_flags = SA_RESETHAND | SA_RESTART;
  sigaction(SIGINT, &action, &previous_int);
  sigaction(SIGTERM, &action, &previous_term);
}

InterruptGuard::~InterruptGuard() {
  sigaction(SIGINT, &previous_int, nullptr);
  sigaction(SIGTERM, &previous_term, nullptr);
}

int interrupt_signal() noexcept { return static_cast<int>(received_signal); }

}  // namespace tomp::cli
