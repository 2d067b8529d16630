// The journals' single writer thread: every pushed row is written, in order, in
// batches; a write error never escapes push() and comes back from stop().
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "io/store/background_writer.hpp"

namespace attain {
namespace {

TEST(BackgroundWriter, WritesEveryRowInOrderFromManyThreads) {
  std::vector<int> written;
  std::atomic<int> batches{0};
  const auto start = std::chrono::steady_clock::now();
  store::BackgroundWriter<int> writer([&](const std::vector<int>& rows) {
    written.insert(written.end(), rows.begin(), rows.end());
    ++batches;
  });
  std::vector<std::thread> producers;
  for (int p = 0; p < 4; ++p)
    producers.emplace_back([&writer, p] {
      for (int i = 0; i < 500; ++i) writer.push(p * 1000 + i);
    });
  for (auto& t : producers) t.join();
  writer.stop();
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(written.size(), 2000u);
  // Each producer's rows keep their order.
  for (int p = 0; p < 4; ++p) {
    int last = -1;
    for (int v : written)
      if (v / 1000 == p) {
        EXPECT_GT(v, last);
        last = v;
      }
  }
  // Batched: at most one batch per 20 ms (the writer's kMinInterval) and the first
  // and the last. A batch per row would be 2000 in a few milliseconds.
  EXPECT_LE(batches.load(), static_cast<int>(elapsed / 0.020) + 2) << "in " << elapsed << " s";
}

TEST(BackgroundWriter, AWriteErrorComesBackFromStopNotFromPush) {
  std::atomic<int> calls{0};
  store::BackgroundWriter<int> writer([&](const std::vector<int>&) {
    ++calls;
    throw std::runtime_error("disk full");
  });
  EXPECT_NO_THROW(writer.push(1));
  for (int spin = 0; calls.load() == 0 && spin < 1000000; ++spin) std::this_thread::yield();
  ASSERT_EQ(calls.load(), 1);
  EXPECT_NO_THROW(writer.push(2));  // dropped: the writer has stopped at the error
  try {
    writer.stop();
    ADD_FAILURE() << "stop() did not report the write error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "disk full");
  }
  EXPECT_EQ(calls.load(), 1);
}

TEST(BackgroundWriter, StopWithNothingQueuedReturnsAndIsIdempotent) {
  store::BackgroundWriter<int> writer([](const std::vector<int>&) {});
  writer.stop();
  writer.stop();
}

}  // namespace
}  // namespace attain
