// One pool of worker threads for every parallel loop of fls3d (the
// simulator's columns, the solver's sweep rows, the warp cache's pixels), so
// that an evaluation borrows threads instead of starting new ones.
//
// ParallelFor hands items out through an atomic counter and the calling
// thread works too, so a loop always finishes even when every worker is busy
// (a loop inside a loop, or inside another pool's thread). Each item's work
// must write only its own outputs: then results never depend on the thread
// count or the scheduling. Bodies must not throw.
#ifndef FLS3D_UTIL_THREAD_POOL_H_
#define FLS3D_UTIL_THREAD_POOL_H_

#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace fls3d {

// The thread count to use: `requested` if > 0, else the number of cores.
int ResolveThreadCount(int requested);

class ThreadPool {
 public:
  ThreadPool() = default;
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  // Runs body(i) for every i in [0, n) on at most `num_threads` threads, the
  // caller's included (ResolveThreadCount: 0 = all cores), and returns when
  // every item is done. The pool grows to the largest count asked for.
  void ParallelFor(int n, int num_threads,
                   const std::function<void(int)>& body);

  // Worker threads started so far (for tests).
  int num_workers() const;

 private:
  struct Loop;
  void EnsureWorkers(int count);
  void WorkerMain();

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::shared_ptr<Loop>> queue_;  // one entry per helper wanted
  std::vector<std::thread> workers_;
  bool stopping_ = false;
};

// The process's one pool, started on first use.
ThreadPool& SharedThreadPool();

// SharedThreadPool().ParallelFor(n, num_threads, body).
void ParallelFor(int n, int num_threads, const std::function<void(int)>& body);

}  // namespace fls3d

#endif  // FLS3D_UTIL_THREAD_POOL_H_
