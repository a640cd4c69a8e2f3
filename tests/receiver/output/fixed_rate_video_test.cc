#include "receiver/output/fixed_rate_video.h"

#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <future>
#include <mutex>
#include <thread>
#include <vector>

namespace mimic {
namespace {

constexpr Micros kPeriod = 40'000;  // 25 fps

TEST(FrameSlotsTest, OnTimeRendersFillOneSlotEach) {
  FrameSlots slots(kPeriod);
  EXPECT_EQ(slots.Hold(1'000'000), 0);
  for (int k = 1; k <= 10; ++k) EXPECT_EQ(slots.Hold(1'000'000 + k * kPeriod), 1) << k;
  EXPECT_EQ(slots.Finish(), 1);
  EXPECT_EQ(slots.slots_emitted(), 11);
}

TEST(FrameSlotsTest, ALateRenderRepeatsTheFrameBeforeForTheSlotsItMissed) {
  FrameSlots slots(kPeriod);
  slots.Hold(0);
  EXPECT_EQ(slots.Hold(kPeriod), 1);
  // Rendering stalled for three periods: the frame held since slot 1 also
  // stands for slots 2 and 3.
  EXPECT_EQ(slots.Hold(4 * kPeriod), 3);
  EXPECT_EQ(slots.Finish(), 1);
  EXPECT_EQ(slots.slots_emitted(), 5) << "slots 0..4: the video lasts as long as time passed";
}

TEST(FrameSlotsTest, DurationFollowsTheClockNotTheRenderCount) {
  // Renders at a third of the rate for 30 s still make a 30 s video.
  FrameSlots slots(kPeriod);
  int64_t renders = 0;
  for (Micros t = 0; t <= 30'000'000; t += 3 * kPeriod, ++renders) slots.Hold(t);
  slots.Finish();
  EXPECT_EQ(renders, 251);
  EXPECT_EQ(slots.slots_emitted(), 30'000'000 / kPeriod + 1);
}

TEST(FrameSlotsTest, TwoRendersInOneSlotKeepTheLatest) {
  FrameSlots slots(kPeriod);
  slots.Hold(0);
  EXPECT_EQ(slots.Hold(kPeriod), 1);
  EXPECT_EQ(slots.Hold(kPeriod + kPeriod / 4), 0) << "replaces the held frame";
  EXPECT_EQ(slots.Hold(2 * kPeriod), 1);
  EXPECT_EQ(slots.Finish(), 1);
  EXPECT_EQ(slots.slots_emitted(), 3);
}

TEST(FrameSlotsTest, TimerJitterAroundATickStaysInThatTicksSlot) {
  FrameSlots slots(kPeriod);
  slots.Hold(0);
  EXPECT_EQ(slots.Hold(kPeriod - 3'000), 1);
  EXPECT_EQ(slots.Hold(2 * kPeriod + 5'000), 1);
  EXPECT_EQ(slots.Hold(3 * kPeriod - 1'000), 1);
}

TEST(FrameSlotsTest, NothingHeldFillsNothing) {
  FrameSlots slots(kPeriod);
  EXPECT_EQ(slots.Finish(), 0);
  EXPECT_EQ(slots.slots_emitted(), 0);
}

// An image whose first pixel's red channel names it.
RgbImage Frame(int name) { return RgbImage(4, 4, Rgb{static_cast<uint8_t>(name), 0, 0}); }

TEST(FrameRunsTest, AFullQueueFoldsTheNewRunIntoTheLastAsARepeat) {
  FrameRuns runs(2);
  EXPECT_TRUE(runs.Push({Frame(1), 1}));
  EXPECT_TRUE(runs.Push({Frame(2), 3}));
  EXPECT_FALSE(runs.Push({Frame(3), 2})) << "full: frame 3 is dropped";
  EXPECT_EQ(runs.size(), 2u) << "no third image queued";
  EXPECT_EQ(runs.slots(), 6) << "but its slots are kept";
  EXPECT_EQ(runs.folded(), 1);
  const auto first = runs.Pop();
  ASSERT_TRUE(first);
  EXPECT_EQ(first->image.at(0, 0).r, 1);
  EXPECT_EQ(first->times, 1);
  const auto second = runs.Pop();
  ASSERT_TRUE(second);
  EXPECT_EQ(second->image.at(0, 0).r, 2) << "the older image, never one from a later slot";
  EXPECT_EQ(second->times, 5) << "frame 2 repeated for frame 3's slots";
  EXPECT_FALSE(runs.Pop());
  EXPECT_EQ(runs.slots(), 0);
}

TEST(FrameRunsTest, RoomAgainTakesTheNextRunAsItsOwn) {
  FrameRuns runs(1);
  runs.Push({Frame(1), 1});
  runs.Push({Frame(2), 1});  // folded
  ASSERT_TRUE(runs.Pop());
  EXPECT_TRUE(runs.Push({Frame(3), 1}));
  EXPECT_EQ(runs.Pop()->image.at(0, 0).r, 3);
}

// A writer that blocks every write until opened, recording what it wrote.
class GateWriter final : public FrameWriter {
 public:
  struct Gate {
    std::mutex mu;
    std::condition_variable cv;
    bool open = false;
    int entered = 0;         // writes begun
    std::vector<int> names;  // each frame's image, in order
    int writes = 0, repeats = 0;
    int fail_at = -1;  // the write (0-based) that fails
    bool closed = false;
    std::chrono::milliseconds each{0};  // time a write takes once open
    bool WaitForWrite() {
      std::unique_lock<std::mutex> lock(mu);
      return cv.wait_for(lock, std::chrono::seconds(20), [this] { return entered > 0; });
    }
    void Open() {
      {
        std::lock_guard<std::mutex> lock(mu);
        open = true;
      }
      cv.notify_all();
    }
  };
  explicit GateWriter(Gate& gate) : gate_(gate) {}
  Status Write(const RgbImage& frame) override {
    std::unique_lock<std::mutex> lock(gate_.mu);
    ++gate_.entered;
    gate_.cv.notify_all();
    gate_.cv.wait(lock, [this] { return gate_.open; });
    return Record(lock, frame.at(0, 0).r, &gate_.writes);
  }
  Status Repeat() override {
    std::unique_lock<std::mutex> lock(gate_.mu);
    if (last_ < 0) return Internal("a repeat before any frame");
    return Record(lock, last_, &gate_.repeats);
  }
  Status Close() override {
    std::lock_guard<std::mutex> lock(gate_.mu);
    gate_.closed = true;
    return Status::Ok();
  }

 private:
  // One frame of image `name` into the file, counted in *count, unless it
  // is the write that fails; then the write's time, outside the lock.
  Status Record(std::unique_lock<std::mutex>& lock, int name, int* count) {
    if (static_cast<int>(gate_.names.size()) == gate_.fail_at) return IoError("encoder died");
    last_ = name;
    gate_.names.push_back(name);
    ++*count;
    lock.unlock();
    std::this_thread::sleep_for(gate_.each);
    return Status::Ok();
  }

  Gate& gate_;
  int last_ = -1;
};

TEST(FixedRateVideoTest, AStuckEncoderDoesNotHoldBackTheRenderLoop) {
  GateWriter::Gate gate;  // shut: the encoder takes no frame until opened
  auto video = FixedRateVideo::Create(std::make_unique<GateWriter>(gate), kPeriod,
                                      FixedRateVideo::WhenBehind::kFold);
  ASSERT_TRUE(video->Add(Frame(0), 0).ok());
  ASSERT_TRUE(video->Add(Frame(1), kPeriod).ok());
  ASSERT_TRUE(gate.WaitForWrite()) << "frame 0 went to the encoder";
  // 48 more renders, one a slot, while the encoder is stuck on frame 0:
  // each Add must return at once (a synchronous writer would wait here
  // forever).
  auto renders = std::async(std::launch::async, [&] {
    for (int k = 2; k < 50; ++k) {
      if (!video->Add(Frame(k), k * kPeriod).ok()) return false;
    }
    return true;
  });
  ASSERT_EQ(renders.wait_for(std::chrono::seconds(20)), std::future_status::ready)
      << "the render loop waited for the encoder";
  EXPECT_TRUE(renders.get());
  EXPECT_EQ(video->frames_written(), 0);
  EXPECT_EQ(video->frames_waiting(), 49) << "slots 0..48 handed over, 49 held";
  gate.Open();
  ASSERT_TRUE(video->Close().ok());
  // The encoder was writing frame 0 and had room for 1 and 2 only: the
  // renders after were dropped and frame 2 repeated for their slots. The
  // newest render, 49, still ends the file.
  std::vector<int> expected = {0, 1};
  expected.insert(expected.end(), 47, 2);
  expected.push_back(49);
  EXPECT_EQ(gate.names, expected);
  EXPECT_EQ(video->frames_written(), 50) << "every slot: the file lasts as long as time passed";
  EXPECT_EQ(gate.writes, 4);
  EXPECT_EQ(video->frames_repeated(), 46);
  EXPECT_EQ(video->renders_dropped(), 46);
  EXPECT_TRUE(gate.closed);
}

TEST(FixedRateVideoTest, ARepeatIsACountNotACopy) {
  GateWriter::Gate gate;
  gate.Open();
  auto video = FixedRateVideo::Create(std::make_unique<GateWriter>(gate), kPeriod,
                                      FixedRateVideo::WhenBehind::kFold);
  ASSERT_TRUE(video->Add(Frame(7), 0).ok());
  // Rendering stalled for 30 slots: frame 7 stands for all of them.
  ASSERT_TRUE(video->Add(Frame(8), 30 * kPeriod).ok());
  ASSERT_TRUE(video->Close().ok());
  std::vector<int> expected(30, 7);
  expected.push_back(8);
  EXPECT_EQ(gate.names, expected);
  EXPECT_EQ(gate.writes, 2) << "each image converted and handed to the encoder once";
  EXPECT_EQ(gate.repeats, 29);
  EXPECT_EQ(video->frames_repeated(), 29);
  EXPECT_EQ(video->renders_dropped(), 0);
}

TEST(FixedRateVideoTest, AnOfflineVideoWaitsForTheEncoderAndKeepsEveryRender) {
  GateWriter::Gate gate;
  gate.each = std::chrono::milliseconds(2);  // slower than the renders below
  gate.Open();
  auto video = FixedRateVideo::Create(std::make_unique<GateWriter>(gate), kPeriod,
                                      FixedRateVideo::WhenBehind::kWait);
  for (int k = 0; k < 20; ++k) ASSERT_TRUE(video->Add(Frame(k), k * kPeriod).ok());
  ASSERT_TRUE(video->Close().ok());
  std::vector<int> expected;
  for (int k = 0; k < 20; ++k) expected.push_back(k);
  EXPECT_EQ(gate.names, expected);
  EXPECT_EQ(video->renders_dropped(), 0);
  EXPECT_EQ(video->frames_repeated(), 0);
}

TEST(FixedRateVideoTest, AnEncoderErrorFailsTheVideo) {
  GateWriter::Gate gate;
  gate.fail_at = 2;
  gate.Open();
  auto video = FixedRateVideo::Create(std::make_unique<GateWriter>(gate), kPeriod,
                                      FixedRateVideo::WhenBehind::kFold);
  for (int k = 0; k < 5; ++k) (void)video->Add(Frame(k), k * kPeriod);
  EXPECT_EQ(video->Close().code(), StatusCode::kIoError);
  EXPECT_FALSE(gate.closed) << "a failed file is not finished";
}

TEST(FixedRateVideoTest, DroppingAnUnclosedVideoStopsWritingItsRepeats) {
  GateWriter::Gate gate;
  gate.each = std::chrono::milliseconds(1);
  gate.Open();
  {
    auto video = FixedRateVideo::Create(std::make_unique<GateWriter>(gate), kPeriod,
                                        FixedRateVideo::WhenBehind::kFold);
    ASSERT_TRUE(video->Add(Frame(1), 0).ok());
    ASSERT_TRUE(video->Add(Frame(2), 100'000 * kPeriod).ok());  // 100000 repeats to write
  }
  std::lock_guard<std::mutex> lock(gate.mu);
  EXPECT_LT(gate.names.size(), 100'000u);
  EXPECT_FALSE(gate.closed);
}

}  // namespace
}  // namespace mimic
