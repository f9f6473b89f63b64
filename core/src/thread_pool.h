// A fixed pool of worker threads for ParallelFor. Work is split by index, so results do not
// depend on the thread count or on scheduling.
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace choreo::core {

class ThreadPool {
 public:
  /// `threads` ≥ 1 counts the calling thread; 1 means everything runs inline.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  /// Calls fn(i) for i in [0, n), spread over the workers and the caller; returns when all are
  /// done. fn must not throw.
  void ParallelFor(size_t n, const std::function<void(size_t)>& fn);
  int threads() const { return static_cast<int>(workers_.size()) + 1; }

 private:
  // one ParallelFor call; lives on the caller's stack until every worker has let go of it
  struct Job {
    const std::function<void(size_t)>* fn;
    size_t size;
    std::atomic<size_t> next{0};  // indices are claimed without the lock
  };
  void WorkerLoop();
  static void RunShare(Job& job);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  Job* job_ = nullptr;   // the current job, or nullptr between jobs
  int holders_ = 0;      // workers inside the current job
  std::atomic<uint64_t> generation_{0};  // read without the lock while spinning
  bool stop_ = false;
};

}  // namespace choreo::core
