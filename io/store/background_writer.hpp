// The single writer of a journal: compute threads hand finished rows to push(),
// which only queues them; one thread of its own writes whatever has queued up as
// one batch, at most every kMinInterval (so one pair of flushes serves every row
// that finished meanwhile), and
// is the only thread that touches the file while the run goes on. A write error
// stops the writer; push() then drops rows (it runs inside OpenMP regions, where an
// exception must not escape) and stop() rethrows the error on the caller's thread.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace attain::store {

template <class Row>
class BackgroundWriter {
 public:
  using WriteBatch = std::function<void(const std::vector<Row>&)>;

  explicit BackgroundWriter(WriteBatch write) : write_(std::move(write)), thread_([this] { loop(); }) {}
  ~BackgroundWriter() {
    try {
      stop();
    } catch (...) {
      // Reported by an explicit stop(); a destructor during unwinding stays quiet.
    }
  }
  BackgroundWriter(const BackgroundWriter&) = delete;
  BackgroundWriter& operator=(const BackgroundWriter&) = delete;

  void push(const Row& row) noexcept {
    try {
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        if (error_ || stopping_) return;
        queue_.push_back(row);  // the copy, too, inside the try
      }
      wake_.notify_one();
    } catch (...) {
      // Out of memory while queueing: the row is lost to the journal (a resume
      // recomputes it), the run goes on.
    }
  }

  // Whether a write has failed (the run may as well stop); safe from any thread.
  [[nodiscard]] bool failed() const noexcept { return failed_.load(std::memory_order_relaxed); }

  // Writes everything queued, ends the thread, rethrows a write error.
  void stop() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_one();
    if (thread_.joinable()) thread_.join();
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  }

 private:
  void loop() {
    auto last_batch = std::chrono::steady_clock::now() - kMinInterval;
    for (;;) {
      std::vector<Row> batch;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
        // Rows that finish within kMinInterval of the last batch join the next one:
        // fast tasks (a thousand identification starts a second) would otherwise make
        // a batch, and its flushes, each.
        wake_.wait_until(lock, last_batch + kMinInterval, [this] { return stopping_; });
        if (queue_.empty()) return;  // stopping, and nothing left to write
        batch.swap(queue_);
      }
      last_batch = std::chrono::steady_clock::now();
      try {
        write_(batch);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex_);
        error_ = std::current_exception();
        failed_.store(true, std::memory_order_relaxed);
        queue_.clear();
        return;
      }
    }
  }

  // At most this long between a row's finishing and its batch's start (while the
  // writer is not busy): what a kill -9 can lose beyond the rows being written.
  static constexpr std::chrono::milliseconds kMinInterval{20};

  WriteBatch write_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<Row> queue_;
  bool stopping_ = false;
  std::exception_ptr error_;
  std::atomic<bool> failed_{false};
  std::thread thread_;  // last: starts once everything above exists
};

}  // namespace attain::store
