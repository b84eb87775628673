// SPDX-License-Identifier: Apache-2.0
// SIGINT/SIGTERM during a solve: the handler only records the signal; the solver's iteration
// callback polls it and asks SLSQP to stop (nlp::CallbackAction::kStop), so the solve ends at
// an accepted iterate with status "interrupted" and the result files are still written.
#pragma once

namespace tomp::cli {

/// While alive, SIGINT and SIGTERM set a flag instead of ending the process. The handlers are
/// one-shot (SA_RESETHAND): a second Ctrl-C, e.g. during a long iteration, ends the process at
/// once. The destructor restores the previous handlers.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
};

/// The signal received since the guard was installed (SIGINT or SIGTERM), 0 when none.
int interrupt_signal() noexcept;

}  // namespace tomp::cli
