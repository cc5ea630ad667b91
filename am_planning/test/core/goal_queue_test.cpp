// GoalQueue: the planning nodelet's callback -> worker hand-over (bounded FIFO, map-change
// flag, stop). Property tests from one and from several threads; make sanitize runs the
// multi-threaded ones under ThreadSanitizer.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <future>
#include <memory>
#include <set>
#include <thread>
#include <vector>

#include "am_planning/planner/goal_queue.h"

using am_planning::GoalQueue;

namespace {

struct Job {
  int producer{-1};
  int seq{-1};
  std::shared_ptr<std::promise<int>> reply;  ///< as the service and the action wait on theirs
};

using Queue = GoalQueue<Job>;

Job job(int producer, int seq) {
  Job j;
  j.producer = producer;
  j.seq = seq;
  j.reply = std::make_shared<std::promise<int>>();
  return j;
}

}  // namespace

TEST(GoalQueue, FifoUpToCapacityThenFullWithTheJobLeftToTheCaller) {
  Queue q(3);
  for (int i = 0; i < 3; ++i) {
    Job j = job(0, i);
    EXPECT_EQ(q.push(&j), Queue::Push::kQueued);
  }
  Job extra = job(0, 99);
  EXPECT_EQ(q.push(&extra), Queue::Push::kFull);
  EXPECT_EQ(extra.seq, 99);  // not moved from: the caller answers it
  EXPECT_TRUE(extra.reply);
  EXPECT_EQ(q.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    Job got;
    ASSERT_EQ(q.next(&got), Queue::Next::kJob);
    EXPECT_EQ(got.seq, i);
  }
  EXPECT_EQ(q.size(), 0u);
  EXPECT_THROW(Queue(0), std::invalid_argument);
}

TEST(GoalQueue, MapChangeGoesBeforeQueuedJobsAndTheFirstRevisionIsNoChange) {
  Queue q(4);
  Job a = job(0, 1);
  ASSERT_EQ(q.push(&a), Queue::Push::kQueued);
  q.mapRevision(7);  // the map every plan was made on
  q.mapRevision(7);
  Job got;
  ASSERT_EQ(q.next(&got), Queue::Next::kJob);
  EXPECT_EQ(got.seq, 1);
  Job b = job(0, 2);
  ASSERT_EQ(q.push(&b), Queue::Push::kQueued);
  q.mapRevision(9);
  q.mapRevision(12);  // two changes before the worker looks: one re-check
  EXPECT_EQ(q.next(&got), Queue::Next::kMapChanged);
  ASSERT_EQ(q.next(&got), Queue::Next::kJob);
  EXPECT_EQ(got.seq, 2);
}

TEST(GoalQueue, StopWakesTheWorkerRefusesPushesAndHandsBackTheRest) {
  Queue q(2);
  std::promise<Queue::Next> seen;
  std::thread worker([&] {
    Job j;
    seen.set_value(q.next(&j));  // blocks: nothing queued
  });
  q.stop();
  worker.join();
  EXPECT_EQ(seen.get_future().get(), Queue::Next::kStopped);
  Job late = job(1, 1);
  EXPECT_EQ(q.push(&late), Queue::Push::kStopping);
  EXPECT_TRUE(late.reply);
  EXPECT_TRUE(q.takeAll().empty());

  Queue r(2);
  Job a = job(0, 0), b = job(0, 1);
  ASSERT_EQ(r.push(&a), Queue::Push::kQueued);
  ASSERT_EQ(r.push(&b), Queue::Push::kQueued);
  r.stop();
  Job j;
  EXPECT_EQ(r.next(&j), Queue::Next::kStopped);  // stop wins over queued jobs
  const std::vector<Job> left = r.takeAll();
  ASSERT_EQ(left.size(), 2u);
  EXPECT_EQ(left[0].seq, 0);
  EXPECT_EQ(left[1].seq, 1);
}

// Producers on several threads (the manager's callback threads, the service thread, the action
// server) push while one worker solves and a timer thread reports map revisions (every
// millisecond: a change goes before every job, so changes in a tight loop would starve the
// goals; the nodelet polls the map at 10 Hz); then the queue drains and stops. Every job is
// answered exactly once: solved by the worker or refused as full at the push; the queue never
// holds more than its capacity.
TEST(GoalQueue, ManyProducersOneWorkerEveryJobAnsweredOnce) {
  constexpr int kProducers = 4, kJobs = 3000, kCapacity = 8;
  Queue q(kCapacity);
  std::atomic<int> solved{0}, map_checks{0}, over_capacity{0};
  std::atomic<bool> producing{true};
  std::thread worker([&] {
    for (;;) {
      Job j;
      const Queue::Next n = q.next(&j);
      if (n == Queue::Next::kStopped) break;
      if (n == Queue::Next::kMapChanged) {
        ++map_checks;
        continue;
      }
      if (q.size() > static_cast<std::size_t>(kCapacity)) ++over_capacity;
      j.reply->set_value(j.producer * kJobs + j.seq);
      ++solved;
    }
  });
  std::thread revisions([&] {
    uint64_t rev = 1;
    while (producing.load()) {
      q.mapRevision(rev++);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  });
  std::vector<std::vector<std::future<int>>> futures(kProducers);
  std::vector<int> refused(kProducers, 0);
  std::vector<std::thread> producers;
  for (int p = 0; p < kProducers; ++p) {
    producers.emplace_back([&, p] {
      for (int s = 0; s < kJobs; ++s) {
        Job j = job(p, s);
        std::future<int> f = j.reply->get_future();
        const Queue::Push r = q.push(&j);
        if (r == Queue::Push::kQueued) {
          futures[p].push_back(std::move(f));
        } else {
          EXPECT_EQ(r, Queue::Push::kFull);
          j.reply->set_value(-1);  // the caller answers a refused job
          ++refused[p];
        }
      }
    });
  }
  for (auto& t : producers) t.join();
  producing = false;
  revisions.join();
  while (q.size() > 0) std::this_thread::yield();  // the worker solves what is queued
  q.stop();
  worker.join();
  int handed_back = 0;
  for (Job& j : q.takeAll()) {
    j.reply->set_value(-2);
    ++handed_back;
  }
  std::set<int> answers;
  int queued = 0;
  for (int p = 0; p < kProducers; ++p) {
    EXPECT_EQ(static_cast<int>(futures[p].size()) + refused[p], kJobs);
    for (auto& f : futures[p]) {
      ++queued;
      const int v = f.get();  // every queued job was answered (no hang)
      if (v >= 0) {
        EXPECT_TRUE(answers.insert(v).second) << "job " << v << " solved twice";
      }
    }
  }
  EXPECT_EQ(handed_back, 0);  // drained before the stop
  EXPECT_EQ(solved.load(), queued);
  EXPECT_EQ(static_cast<int>(answers.size()), solved.load());
  EXPECT_GT(solved.load(), 0);
  EXPECT_EQ(over_capacity.load(), 0);
}

TEST(GoalQueue, NextWithinTimesOutWhenIdleAndOtherwiseActsAsNext) {
  Queue q(2);
  Job got;
  EXPECT_EQ(q.nextWithin(&got, 0.01), Queue::Next::kTimeout);
  Job a = job(0, 5);
  ASSERT_EQ(q.push(&a), Queue::Push::kQueued);
  ASSERT_EQ(q.nextWithin(&got, 10.0), Queue::Next::kJob);
  EXPECT_EQ(got.seq, 5);
  q.mapRevision(1);
  q.mapRevision(2);
  EXPECT_EQ(q.nextWithin(&got, 10.0), Queue::Next::kMapChanged);
  // A push from another thread wakes a waiting worker before its timeout.
  std::thread producer([&q] {
    Job b = job(1, 6);
    q.push(&b);
  });
  EXPECT_EQ(q.nextWithin(&got, 30.0), Queue::Next::kJob);
  producer.join();
  EXPECT_EQ(got.seq, 6);
  q.stop();
  EXPECT_EQ(q.nextWithin(&got, 10.0), Queue::Next::kStopped);
}
