// ParallelFor and WorkerCount (core/parallel.h): every index once, results
// in index order whatever the thread count, a worker's exception on the
// caller, one worker on the calling thread, and what a thread count means.

#include "core/parallel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace octoarm {
namespace {

TEST(ParallelFor, RunsEveryIndexExactlyOnceForAnyWorkerCount) {
  for (int workers = 1; workers <= 5; ++workers) {
    std::vector<std::atomic<int>> runs(200);
    ParallelFor(runs.size(), workers, [&](std::size_t i) { ++runs[i]; });
    for (std::size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(runs[i].load(), 1) << "index " << i << ", " << workers;
  }
}

TEST(ParallelFor, ReturnsTheResultsInIndexOrder) {
  for (int workers = 1; workers <= 5; ++workers) {
    const std::vector<std::string> results =
        ParallelFor(100, workers, [](std::size_t i) { return std::to_string(i * i); });
    ASSERT_EQ(results.size(), 100u) << workers << " workers";
    for (std::size_t i = 0; i < results.size(); ++i) EXPECT_EQ(results[i], std::to_string(i * i)) << workers;
  }
}

TEST(ParallelFor, RunsOnAtMostTheWorkersAndAtMostOneThreadPerIndex) {
  for (const auto& [count, workers] : {std::pair<std::size_t, int>{2, 8}, {100, 3}}) {
    std::mutex mutex;
    std::set<std::thread::id> threads;
    ParallelFor(count, workers, [&](std::size_t) {
      const std::lock_guard lock(mutex);
      threads.insert(std::this_thread::get_id());
    });
    EXPECT_LE(threads.size(), std::min<std::size_t>(count, workers)) << count << " indices, " << workers;
  }
}

TEST(ParallelFor, OneWorkerRunsEveryIndexOnTheCallingThreadInOrder) {
  const std::thread::id caller = std::this_thread::get_id();
  std::vector<std::size_t> order;
  ParallelFor(10, 1, [&](std::size_t i) {
    EXPECT_EQ(std::this_thread::get_id(), caller);
    order.push_back(i);
  });
  EXPECT_EQ(order, (std::vector<std::size_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
}

TEST(ParallelFor, ZeroIndicesCallNothing) {
  for (int workers = 1; workers <= 3; ++workers) {
    ParallelFor(0, workers, [](std::size_t) { ADD_FAILURE() << "called"; });
    EXPECT_TRUE(ParallelFor(0, workers, [](std::size_t i) { return i; }).empty());
  }
}

TEST(ParallelFor, AnExceptionInOneIndexReachesTheCallerAfterEveryThreadHasEnded) {
  for (int workers = 1; workers <= 4; ++workers) {
    std::atomic<int> running{0};
    try {
      ParallelFor(100, workers, [&](std::size_t i) {
        ++running;
        if (i == 7) {
          --running;
          throw std::runtime_error("index 7");
        }
        --running;
      });
      ADD_FAILURE() << "no exception, " << workers << " workers";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "index 7");
    }
    EXPECT_EQ(running.load(), 0) << workers << " workers";
  }
}

TEST(ParallelFor, OneWorkerStopsAtTheFirstException) {
  std::vector<std::size_t> ran;
  EXPECT_THROW(ParallelFor(10, 1,
                           [&](std::size_t i) {
                             ran.push_back(i);
                             if (i == 3) throw std::runtime_error("index 3");
                           }),
               std::runtime_error);
  EXPECT_EQ(ran, (std::vector<std::size_t>{0, 1, 2, 3}));
}

TEST(ParallelFor, TheFirstOfSeveralExceptionsIsRethrown) {
  // Every index throws; the one rethrown is one of them, whole.
  for (int workers = 1; workers <= 4; ++workers) {
    try {
      ParallelFor(20, workers, [](std::size_t i) -> void { throw std::out_of_range(std::to_string(i)); });
      ADD_FAILURE() << "no exception";
    } catch (const std::out_of_range& e) {
      const int index = std::stoi(e.what());
      EXPECT_GE(index, 0);
      EXPECT_LT(index, 20);
      if (workers == 1) {
        EXPECT_EQ(index, 0);
      }
    }
  }
}

TEST(WorkerCount, APositiveCountIsThatCountAndZeroIsOnePerCore) {
  EXPECT_EQ(WorkerCount(1), 1);
  EXPECT_EQ(WorkerCount(3), 3);
  EXPECT_EQ(WorkerCount(64), 64);
  EXPECT_EQ(WorkerCount(0), std::max(1, static_cast<int>(std::thread::hardware_concurrency())));
  EXPECT_GE(WorkerCount(0), 1);
}

TEST(WorkerCount, ANegativeCountIsRefused) {
  try {
    WorkerCount(-1);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "worker count: must be >= 0 (0: one per core), got -1");
  }
}

}  // namespace
}  // namespace octoarm
