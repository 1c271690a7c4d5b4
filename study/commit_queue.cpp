#include "study/commit_queue.h"

#include <exception>
#include <utility>

namespace gesturelab::study {

CommitQueue::CommitQueue(CommitFn commit) : commit_(std::move(commit)) {
  committer_ = std::thread([this] { loop(); });
}

CommitQueue::~CommitQueue() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stopping_ = true;
  }
  work_cv_.notify_one();
  if (committer_.joinable()) committer_.join();
}

std::shared_ptr<CommitQueue::Batch> CommitQueue::enqueue(Op store_op, Op rdb_op) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!pending_) pending_ = std::make_shared<Batch>();
  if (store_op) pending_->writes.store_ops.push_back(std::move(store_op));
  if (rdb_op) pending_->writes.rdb_ops.push_back(std::move(rdb_op));
  work_cv_.notify_one();
  return pending_;
}

std::string CommitQueue::wait(const std::shared_ptr<Batch>& b) {
  std::unique_lock<std::mutex> lock(mu_);
  b->cv.wait(lock, [&] { return b->done; });
  return b->error;
}

void CommitQueue::loop() {
  std::unique_lock<std::mutex> lock(mu_);
  while (true) {
    work_cv_.wait(lock, [&] { return pending_ != nullptr || stopping_; });
    if (!pending_) return;
    const std::shared_ptr<Batch> b = std::move(pending_);
    pending_.reset();
    lock.unlock();
    std::string error;
    try {
      commit_(b->writes);
    } catch (const std::exception& e) {
      error = e.what();
      broken_ = true;
    }
    lock.lock();
    b->error = std::move(error);
    b->done = true;
    b->cv.notify_all();
  }
}

}  // namespace gesturelab::study
