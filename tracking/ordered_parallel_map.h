#pragma once
// Tracking-internal: a streaming map over a sequence of unknown length. One
// thread produces items in order, `threads` workers map them in parallel,
// and the calling thread consumes the results in the producer's order.
//
// Not ParallelFor (core/parallel.h) or cv::parallel_for_: they split a range
// known in advance and return when all of it is done, in no order, while here the items are decoded frames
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
#include <type_traits>
#include <utility>

#include "core/parallel.h"

namespace octoarm::tracking {

namespace ordered_parallel_map_detail {

// The state the threads share; every member is guarded by `mutex_`.
template <typename Item, typename Result>
class Pipeline {
 public:
  explicit Pipeline(int capacity) : capacity_(capacity) {}

  template <typename Produce>
  void RunProducer(Produce& produce) {
    while (true) {
      {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return stop_ || produced_ - consumed_ < capacity_; });
        if (stop_) return;
      }
      std::optional<Item> item;
      try {
        item = produce();
      } catch (...) {
        Fail(std::current_exception());
        return;
      }
      std::lock_guard lock(mutex_);
      if (!item) {
        producer_ended_ = true;
        changed_.notify_all();
        return;
      }
      waiting_.emplace(produced_++, std::move(*item));
      changed_.notify_all();
    }
  }

  template <typename Work>
  void RunWorker(Work& work) {
    while (true) {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [&] { return stop_ || !waiting_.empty() || producer_ended_; });
      if (stop_ || waiting_.empty()) return;
      auto node = waiting_.extract(waiting_.begin());
      lock.unlock();
      try {
        Result result = work(std::move(node.mapped()));
        lock.lock();
        done_.emplace(node.key(), std::move(result));
        changed_.notify_all();
      } catch (...) {
        if (lock.owns_lock()) lock.unlock();
        Fail(std::current_exception());
        return;
      }
    }
  }

  // Until every item is consumed or the pipeline stops; then stops it.
  template <typename Consume>
  void RunConsumer(Consume& consume) {
    while (true) {
      std::unique_lock lock(mutex_);
      changed_.wait(lock,
                    [&] { return stop_ || done_.count(consumed_) || (producer_ended_ && consumed_ == produced_); });
      if (stop_ || !done_.count(consumed_)) break;
      auto node = done_.extract(consumed_);
      lock.unlock();
      try {
        consume(std::move(node.mapped()));
      } catch (...) {
        Fail(std::current_exception());
        break;
      }
      lock.lock();
      ++consumed_;
      changed_.notify_all();
    }
    Stop();
  }

  // No further item is produced, mapped or consumed; idempotent.
  void Stop() {
    std::lock_guard lock(mutex_);
    stop_ = true;
    changed_.notify_all();
  }

  // The first failure, once every thread has ended.
  std::exception_ptr failure() const { return failure_; }

 private:
  void Fail(std::exception_ptr error) {
    std::lock_guard lock(mutex_);
    if (!failure_) failure_ = std::move(error);
    stop_ = true;
    changed_.notify_all();
  }

  const long capacity_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::map<long, Item> waiting_;  // produced, not yet taken by a worker; by sequence.
  std::map<long, Result> done_;   // mapped, not yet consumed.
  long produced_ = 0, consumed_ = 0;
  bool producer_ended_ = false, stop_ = false;
  std::exception_ptr failure_;
};

}  // namespace ordered_parallel_map_detail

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
  ordered_parallel_map_detail::Pipeline<Item, Result> pipeline(std::max(1, capacity));
  {
    WorkerThreads group;
    // However this scope is left (a thread that cannot start, an allocation
    // failure outside `consume`), the pipeline is stopped before its threads
    // are joined, and they are joined before the pipeline is destroyed.
    struct StopOnExit {
      ordered_parallel_map_detail::Pipeline<Item, Result>& pipeline;
      ~StopOnExit() { pipeline.Stop(); }
    } stop_on_exit{pipeline};
    group.Start([&] { pipeline.RunProducer(produce); });
    for (int w = 0; w < std::max(1, threads); ++w) group.Start([&] { pipeline.RunWorker(work); });
    pipeline.RunConsumer(consume);
  }
  if (pipeline.failure()) std::rethrow_exception(pipeline.failure());
}

}  // namespace octoarm::tracking
