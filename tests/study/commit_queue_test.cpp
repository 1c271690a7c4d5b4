// The group commit (study/commit_queue.h) without a database: writes that arrive while a commit
// runs go into one next batch in their order, each waiter learns its own batch's outcome, a
// failed batch breaks the queue, and the destructor commits what is pending.
#include "study/commit_queue.h"

#include <gtest/gtest.h>

#include <atomic>
#include <future>
#include <stdexcept>

namespace gesturelab::study {
namespace {

// A commit function that records each batch's ops (by running them) and can be held.
struct Recorder {
  std::mutex mu;
  std::vector<std::vector<std::string>> batches;  // per batch: store ops, then "|", rdb ops
  std::vector<std::string>* current = nullptr;
  std::promise<void> first_started;
  std::shared_future<void> release;
  bool held = false;

  void commit(const CommitQueue::Writes& w) {
    {
      std::lock_guard<std::mutex> lock(mu);
      batches.emplace_back();
      current = &batches.back();
    }
    if (held) {
      held = false;
      first_started.set_value();
      release.wait();
    }
    for (const auto& op : w.store_ops) op();
    if (!w.rdb_ops.empty()) log("|");
    for (const auto& op : w.rdb_ops) op();
  }
  void log(const std::string& s) {
    std::lock_guard<std::mutex> lock(mu);
    current->push_back(s);
  }
};

TEST(CommitQueueTest, WritesArrivingDuringACommitShareTheNextBatchInOrder) {
  Recorder rec;
  std::promise<void> release;
  rec.release = release.get_future().share();
  rec.held = true;
  CommitQueue q([&](const CommitQueue::Writes& w) { rec.commit(w); });
  const auto first = q.enqueue([&] { rec.log("s0"); }, nullptr);
  rec.first_started.get_future().wait();  // the committer holds the first batch
  std::vector<std::shared_ptr<CommitQueue::Batch>> next;
  for (int k = 1; k <= 4; ++k)
    next.push_back(q.enqueue(
        [&, k] { rec.log("s" + std::to_string(k)); },
        k % 2 == 0 ? CommitQueue::Op([&, k] { rec.log("r" + std::to_string(k)); }) : nullptr));
  for (const auto& b : next) EXPECT_EQ(b, next[0]);  // one batch
  EXPECT_NE(next[0], first);
  release.set_value();
  EXPECT_EQ(q.wait(first), "");
  for (const auto& b : next) EXPECT_EQ(q.wait(b), "");
  ASSERT_EQ(rec.batches.size(), 2u);
  EXPECT_EQ(rec.batches[0], (std::vector<std::string>{"s0"}));
  EXPECT_EQ(rec.batches[1], (std::vector<std::string>{"s1", "s2", "s3", "s4", "|", "r2", "r4"}));
  EXPECT_FALSE(q.broken());
}

TEST(CommitQueueTest, AFailedBatchReportsItsErrorAndBreaksTheQueue) {
  std::atomic<int> calls{0};
  CommitQueue q([&](const CommitQueue::Writes& w) {
    ++calls;
    for (const auto& op : w.store_ops) op();
  });
  EXPECT_EQ(q.wait(q.enqueue([] {}, nullptr)), "");
  EXPECT_FALSE(q.broken());
  const auto bad = q.enqueue([] { throw std::runtime_error("disk full"); }, nullptr);
  EXPECT_EQ(q.wait(bad), "disk full");
  EXPECT_TRUE(q.broken());
  // The queue still commits; refusing later writes is the server's part (it asks broken()).
  EXPECT_EQ(q.wait(q.enqueue([] {}, nullptr)), "");
  EXPECT_TRUE(q.broken());
  EXPECT_EQ(calls, 3);
}

TEST(CommitQueueTest, TheDestructorCommitsWhatIsPending) {
  std::atomic<int> committed{0};
  {
    CommitQueue q([&](const CommitQueue::Writes& w) {
      for (const auto& op : w.rdb_ops) op();
    });
    for (int k = 0; k < 50; ++k) q.enqueue(nullptr, [&] { ++committed; });
  }
  EXPECT_EQ(committed, 50);
}

}  // namespace
}  // namespace gesturelab::study
