// One thread running submitted tasks in submission order; their futures become ready in that
// order. The run uses it so that the (stateful) stress evaluator is only ever touched by one
// thread, while the DEM goes on (pipeline/realization_observer.h).
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <thread>

#include <omp.h>

namespace depostress {

template <class Result>
class OrderedWorker {
 public:
  // `omp_threads`: the OpenMP threads of the worker's own parallel regions.
  explicit OrderedWorker(int omp_threads) : thread_([this, omp_threads] { loop(omp_threads); }) {}
  // Runs what was submitted before, then joins.
  ~OrderedWorker() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  OrderedWorker(const OrderedWorker&) = delete;
  OrderedWorker& operator=(const OrderedWorker&) = delete;

  // An exception thrown by `f` arrives through the future.
  std::future<Result> submit(std::function<Result()> f) {
    std::packaged_task<Result()> task(std::move(f));
    std::future<Result> done = task.get_future();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.push_back(std::move(task));
    }
    wake_.notify_one();
    return done;
  }

 private:
  void loop(int omp_threads) {
    omp_set_num_threads(omp_threads);  // this thread's parallel regions only
    for (;;) {
      std::packaged_task<Result()> task;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [this] { return stop_ || !queue_.empty(); });
        if (queue_.empty()) return;  // stop requested and nothing left
        task = std::move(queue_.front());
        queue_.pop_front();
      }
      task();
    }
  }
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::packaged_task<Result()>> queue_;
  bool stop_ = false;
  std::thread thread_;  // last: starts after the members it uses exist
};

}  // namespace depostress
