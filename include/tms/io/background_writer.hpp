// tms/io/background_writer.hpp: output jobs (writing a VTU snapshot, a checkpoint) run in order on one
// background thread, so that a run keeps stepping on the backend while the host formats and writes
// hundreds of megabytes. A job owns copies of what it writes (the particles downloaded at that step), so
// the simulation may move on at once.
//
//   BackgroundWriter w;
//   w.submit([p = sim.particles(), path] { tms::write_vtu(path, p); });
//   ...
//   w.drain();  // every submitted file is complete (before reporting outputs as consistent, or exiting)
//
// Jobs run one after another in submission order (a PVD index submitted after its VTU sees the VTU
// written). A job that throws stops the queue: the error is rethrown by the next submit() or drain(),
// later jobs are dropped, and the files they would have written are not touched (tms's writers replace
// a file atomically, so no half-written file is left either way). The destructor drains without throwing.
#pragma once

#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>

namespace tms {

class BackgroundWriter {
 public:
  BackgroundWriter() : worker_([this] { work(); }) {}
  BackgroundWriter(const BackgroundWriter&) = delete;
  BackgroundWriter& operator=(const BackgroundWriter&) = delete;
  ~BackgroundWriter() {
    {
      std::unique_lock lock(mutex_);
      idle_.wait(lock, [this] { return jobs_.empty() && !busy_; });
      closing_ = true;
    }
    wake_.notify_all();
    worker_.join();
  }

  // Queues a job; rethrows the error of an earlier job that failed.
  void submit(std::function<void()> job) {
    {
      std::unique_lock lock(mutex_);
      rethrow_locked();
      jobs_.push_back(std::move(job));
    }
    wake_.notify_one();
  }

  // Waits until every queued job has run; rethrows the error of a job that failed.
  void drain() {
    std::unique_lock lock(mutex_);
    idle_.wait(lock, [this] { return jobs_.empty() && !busy_; });
    rethrow_locked();
  }

  // Jobs queued or running now (for progress reports).
  std::size_t pending() const {
    std::unique_lock lock(mutex_);
    return jobs_.size() + (busy_ ? 1 : 0);
  }

 private:
  void rethrow_locked() {
    if (error_) {
      std::exception_ptr e = std::exchange(error_, nullptr);
      std::rethrow_exception(e);
    }
  }

  void work() {
    std::unique_lock lock(mutex_);
    for (;;) {
      wake_.wait(lock, [this] { return closing_ || !jobs_.empty(); });
      if (jobs_.empty()) return;  // closing, nothing left
      std::function<void()> job = std::move(jobs_.front());
      jobs_.pop_front();
      busy_ = true;
      lock.unlock();
      std::exception_ptr failed;
      try {
        job();
      } catch (...) {
        failed = std::current_exception();
      }
      lock.lock();
      busy_ = false;
      if (failed) {
        if (!error_) error_ = failed;
        jobs_.clear();  // what follows a failed write (e.g. the index of a missing snapshot) is dropped
      }
      if (jobs_.empty()) idle_.notify_all();
    }
  }

  mutable std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::deque<std::function<void()>> jobs_;
  bool busy_ = false, closing_ = false;
  std::exception_ptr error_;
  std::thread worker_;  // last: started after every other member exists
};

}  // namespace tms
