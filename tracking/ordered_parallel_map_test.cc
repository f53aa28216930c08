// OrderedParallelMap (tracking/ordered_parallel_map.h): results in input
// order whatever the threads' timing, the bound on items in flight, failures
// anywhere rethrown to the caller with the pipeline stopped, and no items.

#include "tracking/ordered_parallel_map.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace octoarm::tracking {
namespace {

// A producer of 0, 1, ..., count - 1 (count < 0: without end).
auto Counter(int count, std::atomic<int>& produced) {
  return [count, &produced]() -> std::optional<int> {
    const int next = produced.load();
    if (count >= 0 && next >= count) return std::nullopt;
    ++produced;
    return next;
  };
}

// Work that takes longer for some items than for others, so that later
// items often finish first.
void Scramble(int item) { std::this_thread::sleep_for(std::chrono::microseconds(200 * ((item * 7) % 5))); }

TEST(OrderedParallelMap, ResultsReachTheConsumerInInputOrderForAnyThreadCount) {
  for (int threads = 1; threads <= 4; ++threads) {
    std::atomic<int> produced = 0;
    std::vector<std::string> results;
    OrderedParallelMap(
        threads, 4, Counter(100, produced),
        [](int item) {
          Scramble(item);
          return std::to_string(item);
        },
        [&](std::string&& result) { results.push_back(std::move(result)); });
    ASSERT_EQ(results.size(), 100u) << threads << " threads";
    for (int i = 0; i < 100; ++i) EXPECT_EQ(results[i], std::to_string(i)) << threads << " threads";
  }
}

TEST(OrderedParallelMap, AtMostCapacityItemsAreInFlight) {
  constexpr int kCapacity = 3;
  for (int threads = 1; threads <= 4; ++threads) {
    std::atomic<int> produced = 0, in_flight = 0, most = 0;
    auto produce = [&, counter = Counter(40, produced)]() mutable {
      std::optional<int> item = counter();
      if (item) {
        const int now = ++in_flight;
        int seen = most.load();
        while (now > seen && !most.compare_exchange_weak(seen, now)) {
        }
      }
      return item;
    };
    int consumed = 0;
    OrderedParallelMap(
        threads, kCapacity, produce,
        [](int item) {
          Scramble(item);
          return item;
        },
        [&](int&&) {
          // A slow consumer: the producer runs ahead up to the bound.
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
          --in_flight;
          ++consumed;
        });
    EXPECT_EQ(consumed, 40);
    EXPECT_EQ(in_flight.load(), 0);
    EXPECT_EQ(most.load(), kCapacity) << threads << " threads";
  }
}

TEST(OrderedParallelMap, AWorkerExceptionIsRethrownAndStopsThePipeline) {
  constexpr int kCapacity = 4;
  for (int threads = 1; threads <= 4; ++threads) {
    std::atomic<int> produced = 0;
    std::vector<int> consumed;
    auto run = [&] {
      // An endless producer: only the failure can end the run.
      OrderedParallelMap(
          threads, kCapacity, Counter(-1, produced),
          [](int item) {
            if (item == 5) throw std::runtime_error("work failed");
            return item;
          },
          [&](int&& item) { consumed.push_back(item); });
    };
    EXPECT_THROW(
        {
          try {
            run();
          } catch (const std::runtime_error& e) {
            EXPECT_STREQ(e.what(), "work failed");
            throw;
          }
        },
        std::runtime_error);
    // Items before the failed one may or may not have been consumed, in order; none after it.
    ASSERT_LE(consumed.size(), 5u);
    for (std::size_t i = 0; i < consumed.size(); ++i) EXPECT_EQ(consumed[i], static_cast<int>(i));
    EXPECT_LE(produced.load(), 5 + kCapacity);
  }
}

TEST(OrderedParallelMap, AProducerExceptionIsRethrownAndStopsThePipeline) {
  for (int threads = 1; threads <= 4; ++threads) {
    int next = 0;
    std::vector<int> consumed;
    auto produce = [&]() -> std::optional<int> {
      if (next == 10) throw std::invalid_argument("cannot produce");
      return next++;
    };
    EXPECT_THROW(OrderedParallelMap(
                     threads, 4, produce, [](int item) { return item; }, [&](int&& item) { consumed.push_back(item); }),
                 std::invalid_argument);
    EXPECT_EQ(next, 10);
    ASSERT_LE(consumed.size(), 10u);
    for (std::size_t i = 0; i < consumed.size(); ++i) EXPECT_EQ(consumed[i], static_cast<int>(i));
  }
}

TEST(OrderedParallelMap, AConsumerExceptionIsRethrownAndStopsThePipeline) {
  std::atomic<int> produced = 0;
  int consumed = 0;
  EXPECT_THROW(OrderedParallelMap(
                   2, 4, Counter(-1, produced), [](int item) { return item; },
                   [&](int&& item) {
                     if (item == 3) throw std::runtime_error("cannot consume");
                     ++consumed;
                   }),
               std::runtime_error);
  EXPECT_EQ(consumed, 3);
  EXPECT_LE(produced.load(), 3 + 4);
}

TEST(OrderedParallelMap, ZeroItemsCallNeitherWorkNorConsume) {
  for (int threads = 1; threads <= 4; ++threads) {
    std::atomic<int> produced = 0, worked = 0;
    int consumed = 0;
    OrderedParallelMap(
        threads, 2, Counter(0, produced),
        [&](int item) {
          ++worked;
          return item;
        },
        [&](int&&) { ++consumed; });
    EXPECT_EQ(worked.load(), 0);
    EXPECT_EQ(consumed, 0);
  }
}

TEST(OrderedParallelMap, MovesItemsAndResultsWithoutCopies) {
  int next = 0;
  std::vector<int> consumed;
  OrderedParallelMap(
      3, 2,
      [&]() -> std::optional<std::unique_ptr<int>> {
        if (next == 20) return std::nullopt;
        return std::make_unique<int>(next++);
      },
      [](std::unique_ptr<int>&& item) { return std::make_unique<int>(*item * 10); },
      [&](std::unique_ptr<int>&& result) { consumed.push_back(*result); });
  ASSERT_EQ(consumed.size(), 20u);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(consumed[i], 10 * i);
}

}  // namespace
}  // namespace octoarm::tracking
