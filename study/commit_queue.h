// The group commit (docs/study-runner.md, "Durability and group commit"): the writes of every
// request that arrives while a commit runs go into the next batch, which a committer thread hands
// to the commit function in one call (the server: one transaction per connection, one fsync
// each); each request waits for its own batch only. A batch that fails marks the queue broken:
// the server's memory may then be ahead of the database, so it refuses every later write until a
// restart. Thread-safe.
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace gesturelab::study {

class CommitQueue {
 public:
  using Op = std::function<void()>;
  // A batch's writes, in the order they were enqueued, for each of the two connections.
  struct Writes {
    std::vector<Op> store_ops, rdb_ops;
  };
  // Commits one batch; what it throws fails the whole batch (its what() is the error).
  using CommitFn = std::function<void(const Writes&)>;

  // Starts the committer thread.
  explicit CommitQueue(CommitFn commit);
  // Commits what is pending, then stops the committer thread.
  ~CommitQueue();
  CommitQueue(const CommitQueue&) = delete;
  CommitQueue& operator=(const CommitQueue&) = delete;

  class Batch;
  // Adds writes (either may be empty) to the pending batch and returns it. Callers that need
  // their batches in the order of their requests enqueue under their own lock.
  std::shared_ptr<Batch> enqueue(Op store_op, Op rdb_op);
  // Waits until the batch has been committed: empty when it was, else the error (what() of what
  // the commit function threw).
  std::string wait(const std::shared_ptr<Batch>& batch);
  // Whether a batch has failed since the queue started.
  bool broken() const { return broken_; }

 private:
  void loop();

  CommitFn commit_;
  mutable std::mutex mu_;
  std::condition_variable work_cv_;  // the committer waits here for a batch (or stopping)
  std::shared_ptr<Batch> pending_;
  bool stopping_ = false;
  std::atomic<bool> broken_{false};
  std::thread committer_;
};

class CommitQueue::Batch {
  friend class CommitQueue;
  Writes writes;
  bool done = false;
  std::string error;
  std::condition_variable cv;  // notified (with the queue's mutex) when done
};

}  // namespace gesturelab::study
