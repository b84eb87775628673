// SPDX-License-Identifier: Apache-2.0
// A minimal parallel loop for the solver's independent work items (gradient directions,
// multistart's solves): std::thread, no pool, deterministic assignment of items to threads.
#pragma once

#include <algorithm>
#include <atomic>
#include <exception>
#include <system_error>
#include <thread>
#include <vector>

namespace tomp::ocp::detail {

/// Runs body(thread, item) for every item in [0, count) on `threads` threads (thread t takes
/// items t, t + threads, ...; thread 0 is the caller's). A body returning false ends its
/// thread's share (so which failure each thread reports does not depend on timing). An exception of
/// a model function (a bounds-checked access, or the user's own) must not escape a std::thread
/// (std::terminate): each thread catches it with its item, and after the join the one of the lowest
/// item is rethrown, as in a serial run. When the system refuses a thread, its share runs on the
/// calling thread: the results are the same, only later.
template <class Body>
void for_each_item(int threads, int count, Body&& body) {
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(threads));
  std::vector<int> error_item(static_cast<std::size_t>(threads), count);
  std::atomic<bool> stop{false};
  auto work = [&](int thread) {
    for (int item = thread; item < count && !stop.load(std::memory_order_relaxed);
         item += threads) {
      try {
        if (!body(thread, item)) {
          return;
        }
      } catch (...) {
        errors[static_cast<std::size_t>(thread)] = std::current_exception();
        error_item[static_cast<std::size_t>(thread)] = item;
        stop = true;
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(threads - 1));  // only the thread constructor may throw
  int started = 1;
  try {
    for (; started < threads; ++started) {
      pool.emplace_back(work, started);
    }
  } catch (const std::system_error&) {
  }
  work(0);
  for (int thread = started; thread < threads; ++thread) {
    work(thread);
  }
  for (auto& t : pool) {
    t.join();
  }
  const auto first_error = std::min_element(error_item.begin(), error_item.end());
  if (*first_error < count) {
    std::rethrow_exception(errors[static_cast<std::size_t>(first_error - error_item.begin())]);
  }
}

}  // namespace tomp::ocp::detail
