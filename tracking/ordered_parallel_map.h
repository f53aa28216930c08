#pragma once
// Tracking-internal: a streaming map over a sequence of unknown length. One
// thread produces items in order, `threads` workers map them in parallel,
// and the calling thread consumes the results in the producer's order.
//
// Not cv::parallel_for_: it splits a range known in advance and returns when
// all of it is done, in no order, while here the items are decoded frames
// that arrive one by one (the length may be unknown until the video ends),
// must be bounded in memory, and must reach the in-order consumer (the tip
// check, the overlay writer) as soon as their predecessors have.

#include <algorithm>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

namespace octoarm::tracking {

// Runs `produce` (returns std::optional<Item>; nullopt: no more items) on one
// thread, `work` (Item&& -> Result) on `threads` threads (>= 1) and `consume`
// (Result&&) on the calling thread, in the order `produce` returned the
// items. At most `capacity` (>= 1) items are in flight: produced and not yet
// consumed; `produce` is not called while that many are. The first
// exception that `produce`, `work` or `consume` throws stops the pipeline
// (no further item is produced, mapped or consumed) and is rethrown here
// once every thread has ended.
template <typename Produce, typename Work, typename Consume>
void OrderedParallelMap(int threads, int capacity, Produce&& produce, Work&& work, Consume&& consume) {
  using Item = typename std::invoke_result_t<Produce&>::value_type;
  using Result = std::invoke_result_t<Work&, Item&&>;
  threads = std::max(1, threads);
  capacity = std::max(1, capacity);

  std::mutex mutex;
  std::condition_variable changed;
  std::map<long, Item> waiting;   // produced, not yet taken by a worker; by sequence.
  std::map<long, Result> done;    // mapped, not yet consumed.
  long produced = 0, consumed = 0;
  bool producer_ended = false, stop = false;
  std::exception_ptr failure;
  auto fail = [&](std::exception_ptr error) {
    std::lock_guard lock(mutex);
    if (!failure) failure = std::move(error);
    stop = true;
    changed.notify_all();
  };

  std::thread producer([&] {
    while (true) {
      {
        std::unique_lock lock(mutex);
        changed.wait(lock, [&] { return stop || produced - consumed < capacity; });
        if (stop) return;
      }
      std::optional<Item> item;
      try {
        item = produce();
      } catch (...) {
        fail(std::current_exception());
        return;
      }
      std::lock_guard lock(mutex);
      if (!item) {
        producer_ended = true;
        changed.notify_all();
        return;
      }
      waiting.emplace(produced++, std::move(*item));
      changed.notify_all();
    }
  });

  std::vector<std::thread> workers;
  for (int w = 0; w < threads; ++w) {
    workers.emplace_back([&] {
      while (true) {
        std::unique_lock lock(mutex);
        changed.wait(lock, [&] { return stop || !waiting.empty() || producer_ended; });
        if (stop || waiting.empty()) return;
        auto node = waiting.extract(waiting.begin());
        lock.unlock();
        try {
          Result result = work(std::move(node.mapped()));
          lock.lock();
          done.emplace(node.key(), std::move(result));
          changed.notify_all();
        } catch (...) {
          if (lock.owns_lock()) lock.unlock();
          fail(std::current_exception());
          return;
        }
      }
    });
  }

  while (true) {
    std::unique_lock lock(mutex);
    changed.wait(lock, [&] { return stop || done.count(consumed) || (producer_ended && consumed == produced); });
    if (stop || !done.count(consumed)) break;
    auto node = done.extract(consumed);
    lock.unlock();
    try {
      consume(std::move(node.mapped()));
    } catch (...) {
      fail(std::current_exception());
      break;
    }
    lock.lock();
    ++consumed;
    changed.notify_all();
  }
  {
    std::lock_guard lock(mutex);
    stop = true;
    changed.notify_all();
  }
  producer.join();
  for (std::thread& worker : workers) worker.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace octoarm::tracking
