// common/ordered_worker.h: tasks run one at a time on one thread, in submission order, and
// their futures carry their results and exceptions.
#include "common/ordered_worker.h"

#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <stdexcept>
#include <thread>
#include <vector>

namespace ds = depostress;

TEST(OrderedWorker, RunsTasksInSubmissionOrderOnOneThread) {
  std::vector<int> order;  // touched by the worker only
  std::vector<std::thread::id> threads;
  std::vector<std::future<int>> done;
  {
    ds::OrderedWorker<int> worker(1);
    for (int k = 0; k < 20; ++k)
      done.push_back(worker.submit([k, &order, &threads] {
        // Early tasks take longer: a pool would finish them last.
        std::this_thread::sleep_for(std::chrono::microseconds(200 * (20 - k)));
        order.push_back(k), threads.push_back(std::this_thread::get_id());
        return k * k;
      }));
    for (int k = 0; k < 20; ++k) EXPECT_EQ(done[k].get(), k * k);
  }
  ASSERT_EQ(order.size(), 20u);
  for (int k = 0; k < 20; ++k) EXPECT_EQ(order[k], k);
  for (const std::thread::id& t : threads) EXPECT_EQ(t, threads.front());
  EXPECT_NE(threads.front(), std::this_thread::get_id());
}

TEST(OrderedWorker, FuturesBecomeReadyInOrder) {
  ds::OrderedWorker<int> worker(1);
  std::promise<void> gate;
  std::shared_future<void> open = gate.get_future().share();
  std::future<int> first = worker.submit([open] { open.wait(); return 1; });
  std::future<int> second = worker.submit([] { return 2; });
  // The second is quick but queued behind the first, which waits for the gate.
  EXPECT_EQ(second.wait_for(std::chrono::milliseconds(50)), std::future_status::timeout);
  gate.set_value();
  EXPECT_EQ(first.get(), 1);
  EXPECT_EQ(second.get(), 2);
}

TEST(OrderedWorker, AnExceptionArrivesThroughItsFutureAndTheNextTasksStillRun) {
  ds::OrderedWorker<int> worker(1);
  std::future<int> bad = worker.submit([]() -> int { throw std::runtime_error("frame 3 failed"); });
  std::future<int> good = worker.submit([] { return 7; });
  try {
    bad.get();
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "frame 3 failed");
  }
  EXPECT_EQ(good.get(), 7);
}

TEST(OrderedWorker, TheDestructorRunsWhatWasSubmitted) {
  int ran = 0;
  {
    ds::OrderedWorker<int> worker(1);
    for (int k = 0; k < 5; ++k)
      (void)worker.submit([&ran] {
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        return ++ran;
      });
  }
  EXPECT_EQ(ran, 5);
}
