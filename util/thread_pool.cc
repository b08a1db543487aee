#include "util/thread_pool.h"

#include <algorithm>
#include <atomic>

namespace fls3d {

// The shared state of one ParallelFor call. Helpers hold it by shared_ptr: a
// helper that dequeues it after the loop ended finds no item left and never
// touches `body`, whose owner has returned by then.
struct ThreadPool::Loop {
  int n = 0;
  const std::function<void(int)>* body = nullptr;
  std::atomic<int> next{0};
  std::mutex mutex;
  std::condition_variable finished;
  int done = 0;  // items finished, under `mutex`

  // Claims and runs items until none is left.
  void Work() {
    int ran = 0;
    for (int i = next++; i < n; i = next++) {
      (*body)(i);
      ++ran;
    }
    if (ran == 0) return;
    std::lock_guard<std::mutex> guard(mutex);
    done += ran;
    if (done == n) finished.notify_all();
  }
};

int ResolveThreadCount(int requested) {
  if (requested > 0) return requested;
  const unsigned cores = std::thread::hardware_concurrency();
  return cores == 0 ? 1 : static_cast<int>(cores);
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> guard(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (std::thread& worker : workers_) worker.join();
}

void ThreadPool::ParallelFor(int n, int num_threads,
                             const std::function<void(int)>& body) {
  if (n <= 0) return;
  const int threads = std::min(ResolveThreadCount(num_threads), n);
  if (threads <= 1) {
    for (int i = 0; i < n; ++i) body(i);
    return;
  }
  auto loop = std::make_shared<Loop>();
  loop->n = n;
  loop->body = &body;
  {
    std::lock_guard<std::mutex> guard(mutex_);
    EnsureWorkers(threads - 1);
    for (int h = 1; h < threads; ++h) queue_.push_back(loop);
  }
  wake_.notify_all();
  loop->Work();
  std::unique_lock<std::mutex> guard(loop->mutex);
  loop->finished.wait(guard, [&] { return loop->done == n; });
}

int ThreadPool::num_workers() const {
  std::lock_guard<std::mutex> guard(mutex_);
  return static_cast<int>(workers_.size());
}

// Called with mutex_ held.
void ThreadPool::EnsureWorkers(int count) {
  while (static_cast<int>(workers_.size()) < count) {
    workers_.emplace_back([this] { WorkerMain(); });
  }
}

void ThreadPool::WorkerMain() {
  for (;;) {
    std::shared_ptr<Loop> loop;
    {
      std::unique_lock<std::mutex> guard(mutex_);
      wake_.wait(guard, [&] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping, nothing left
      loop = std::move(queue_.front());
      queue_.pop_front();
    }
    loop->Work();
  }
}

ThreadPool& SharedThreadPool() {
  // Never destroyed: loops may still run from other static destructors, and
  // joining threads during exit is not needed.
  static ThreadPool* const pool = new ThreadPool;
  return *pool;
}

void ParallelFor(int n, int num_threads, const std::function<void(int)>& body) {
  SharedThreadPool().ParallelFor(n, num_threads, body);
}

}  // namespace fls3d
