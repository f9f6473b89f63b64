// Worker threads for stepping independent simulators and controllers in parallel.
#include "thread_pool.h"

#include <pthread.h>

namespace choreo::core {

ThreadPool::ThreadPool(int threads) {
  for (int i = 1; i < threads; ++i) {
    workers_.emplace_back([this] { WorkerLoop(); });
    // named so a debugger, top -H and the tests tell the world's workers from the threads that
    // libraries start on their own (Embree's TBB starts some when a device is released); named
    // here, not in the thread, so the name is there as soon as the pool is
    pthread_setname_np(workers_.back().native_handle(), "choreo-worker");
  }
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    // ends a worker's spin at once: a world dropped right after it stepped is joined in
    // microseconds, not after the whole spin (tens of milliseconds on a busy machine)
    ++generation_;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

// takes indices until none are left
void ThreadPool::RunShare(Job& job) {
  for (size_t i = job.next.fetch_add(1); i < job.size; i = job.next.fetch_add(1)) (*job.fn)(i);
}

void ThreadPool::WorkerLoop() {
  uint64_t seen = 0;
  while (true) {
    // steps come back to back: spin briefly before sleeping, since waking a sleeping thread costs
    // a large share of a short phase on virtual machines
    for (int spin = 0; spin < 20000 && generation_.load(std::memory_order_acquire) == seen; ++spin) {
      std::this_thread::yield();
    }
    Job* job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || (generation_ != seen && job_); });
      if (stop_) return;
      seen = generation_;
      job = job_;
      ++holders_;
    }
    RunShare(*job);
    std::lock_guard<std::mutex> lock(mutex_);
    if (--holders_ == 0) done_.notify_all();
  }
}

void ThreadPool::ParallelFor(size_t n, const std::function<void(size_t)>& fn) {
  if (workers_.empty() || n <= 1) {
    for (size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  Job job{&fn, n};
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = &job;
    ++generation_;
  }
  wake_.notify_all();
  RunShare(job);
  // every index is claimed; wait until each worker that picked the job up has finished its part
  std::unique_lock<std::mutex> lock(mutex_);
  job_ = nullptr;
  done_.wait(lock, [&] { return holders_ == 0; });
}

}  // namespace choreo::core
