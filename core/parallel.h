#pragma once
// Threads over the work the project splits itself: how many a `--jobs` or
// `threads` option means (WorkerCount), the threads themselves
// (WorkerThreads) and a loop over indices on them (ParallelFor). OpenCV's
// own loops inside an image (cv::parallel_for_) are OpenCV's.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

namespace octoarm {

// The threads an option asks for: `requested` when positive, 0 for one per
// core (at least 1). Each option is checked where it is read, with the
// message that names it (a command's --jobs, FitOptions::jobs,
// TrackingOptions::threads), so a negative count here is a caller's bug.
inline int WorkerCount(int requested) {
  if (requested < 0) {
    throw std::invalid_argument("worker count: must be >= 0 (0: one per core), got " + std::to_string(requested));
  }
  if (requested > 0) return requested;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

// Threads started beside the calling thread, every one joined when the
// group is destroyed, however its scope is left; declared after the state
// they share, so that the state outlives them.
class WorkerThreads {
 public:
  WorkerThreads() = default;
  WorkerThreads(const WorkerThreads&) = delete;
  WorkerThreads& operator=(const WorkerThreads&) = delete;
  ~WorkerThreads() {
    for (std::thread& thread : threads_) thread.join();
  }

  // fn() on a new thread. An exception leaving it would end the process:
  // fn catches its own and hands them to the caller.
  template <typename Fn>
  void Start(Fn&& fn) {
    threads_.emplace_back(std::forward<Fn>(fn));
  }

 private:
  std::vector<std::thread> threads_;
};

namespace parallel_detail {

template <typename Fn>
void ForEachIndex(std::size_t count, int workers, Fn& fn) {
  const std::size_t threads = std::min<std::size_t>(count, static_cast<std::size_t>(std::max(1, workers)));
  if (threads <= 1) {
    for (std::size_t i = 0; i < count; ++i) fn(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::exception_ptr failure;
  const auto fail = [&](std::exception_ptr error) {
    const std::lock_guard lock(mutex);
    if (!failure) failure = std::move(error);
    next = count;
  };
  const auto work = [&] {
    for (std::size_t i = next++; i < count; i = next++) {
      try {
        fn(i);
      } catch (...) {
        fail(std::current_exception());
        return;
      }
    }
  };
  {
    WorkerThreads group;
    try {
      for (std::size_t t = 1; t < threads; ++t) group.Start(work);
    } catch (...) {
      fail(std::current_exception());  // a thread that cannot start
    }
    work();
  }
  if (failure) std::rethrow_exception(failure);
}

}  // namespace parallel_detail

// fn(0), ..., fn(count - 1), each exactly once, on min(workers, count)
// threads of which the calling thread is one; with one, all run on the
// calling thread in order. The indices are handed out one at a time, so
// their order across threads is not fixed: fn(i) writes only what index i
// owns. When fn returns a value, ParallelFor returns them all, fn(i)'s at
// [i] (a default-constructible type).
//
// The first exception that fn throws (the first in time) stops the loop: no
// further index is handed out, those already running finish, and it is
// rethrown here once every thread has ended.
template <typename Fn>
auto ParallelFor(std::size_t count, int workers, Fn&& fn) {
  using Result = std::invoke_result_t<Fn&, std::size_t>;
  if constexpr (std::is_void_v<Result>) {
    parallel_detail::ForEachIndex(count, workers, fn);
  } else {
    std::vector<Result> results(count);
    auto store = [&](std::size_t i) { results[i] = fn(i); };
    parallel_detail::ForEachIndex(count, workers, store);
    return results;
  }
}

}  // namespace octoarm
