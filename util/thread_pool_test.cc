#include "util/thread_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <thread>
#include <vector>

namespace fls3d {
namespace {

TEST(ThreadPoolTest, RunsEveryItemOnceForAnyThreadCount) {
  for (int threads : {0, 1, 2, 3, 8}) {
    for (int n : {0, 1, 5, 1000}) {
      std::vector<std::atomic<int>> runs(n);
      ParallelFor(n, threads, [&](int i) { ++runs[i]; });
      for (int i = 0; i < n; ++i) {
        ASSERT_EQ(runs[i].load(), 1) << "threads " << threads << " item " << i;
      }
    }
  }
}

TEST(ThreadPoolTest, OneThreadRunsOnTheCallerInOrder) {
  std::vector<int> order;
  const std::thread::id caller = std::this_thread::get_id();
  bool all_on_caller = true;
  ParallelFor(6, 1, [&](int i) {
    order.push_back(i);
    all_on_caller &= std::this_thread::get_id() == caller;
  });
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4, 5}));
  EXPECT_TRUE(all_on_caller);
}

TEST(ThreadPoolTest, ReusesItsWorkersAcrossLoops) {
  ThreadPool pool;
  std::set<std::thread::id> seen;
  std::mutex mutex;
  for (int loop = 0; loop < 20; ++loop) {
    pool.ParallelFor(64, 3, [&](int) {
      std::lock_guard<std::mutex> guard(mutex);
      seen.insert(std::this_thread::get_id());
    });
  }
  // Two workers and the caller, however many loops ran: no new threads.
  EXPECT_EQ(pool.num_workers(), 2);
  EXPECT_LE(seen.size(), 3u);
}

TEST(ThreadPoolTest, NestedLoopsFinishWhenEveryWorkerIsBusy) {
  ThreadPool pool;
  std::atomic<int> inner_items{0};
  pool.ParallelFor(
      4, 4, [&](int) { pool.ParallelFor(50, 4, [&](int) { ++inner_items; }); });
  EXPECT_EQ(inner_items.load(), 4 * 50);
}

TEST(ThreadPoolTest, LoopsFromSeveralThreadsAtOnce) {
  ThreadPool pool;
  std::atomic<long> sum{0};
  std::vector<std::thread> callers;
  for (int c = 0; c < 4; ++c) {
    callers.emplace_back([&] {
      for (int loop = 0; loop < 10; ++loop) {
        pool.ParallelFor(100, 3, [&](int i) { sum += i; });
      }
    });
  }
  for (std::thread& t : callers) t.join();
  EXPECT_EQ(sum.load(), 4L * 10 * (99 * 100 / 2));
}

TEST(ThreadPoolTest, ZeroMeansEveryCore) {
  EXPECT_EQ(ResolveThreadCount(3), 3);
  EXPECT_GE(ResolveThreadCount(0), 1);
  EXPECT_EQ(ResolveThreadCount(0), ResolveThreadCount(-1));
}

}  // namespace
}  // namespace fls3d
