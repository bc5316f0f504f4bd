// The console's worker loop and link tap, the pieces under the robot link's safety path: a job
// posted to the loop runs without waiting out the tick's period, stop() ends the loop at once and
// runs the jobs posted before it, and the tap keeps the bytes each way in order, bounded, for the
// loop to put on the bus (nothing is called out of the client's write).
#include <gtest/gtest.h>

#include <future>

#include "arcos/messages.h"
#include "console/link_tap.h"
#include "console/robot_link.h"
#include "transport/loopback.h"

using namespace waymark;

namespace {

// Starts `loop` with a period of an hour and returns once its first tick has run: a job can then
// only run before the next tick if posting (or stopping) wakes the loop.
void startHourly(console::WorkerLoop& loop) {
  auto ticked = std::make_shared<std::promise<void>>();
  auto first = std::make_shared<bool>(true);
  loop.start(
      [ticked, first] {
        if (*first) ticked->set_value();
        *first = false;
      },
      3600 * 1000);
  ticked->get_future().wait();
}

TEST(WorkerLoop, APostedJobRunsWithoutWaitingForTheNextTick) {
  console::WorkerLoop loop("test");
  std::promise<void> ran;
  startHourly(loop);
  loop.post([&] { ran.set_value(); });
  ran.get_future().wait();  // (ctest's timeout, not an hour, would end a loop that did not wake)
  loop.stop();              // and stop() must not wait out the hour either
  SUCCEED();
}

TEST(WorkerLoop, StopRunsTheJobsPostedBeforeIt) {
  console::WorkerLoop loop("test");
  startHourly(loop);
  int ran = 0;
  for (int i = 0; i < 3; ++i) loop.post([&] { ++ran; });
  loop.stop();
  EXPECT_EQ(ran, 3);
  EXPECT_FALSE(loop.running());
}

TEST(LinkTap, KeepsTheBytesEachWayInOrderForWhoeverTakesThem) {
  auto [a, b] = dev::makeLoopback();
  console::LinkTap tap(*a, /*keep_bytes=*/true);
  const std::vector<uint8_t> estop = dev::arcos::command(dev::arcos::kEStop);
  ASSERT_TRUE(tap.write(estop.data(), estop.size()));
  const uint8_t reply[] = {1, 2, 3};
  ASSERT_TRUE(b->write(reply, sizeof reply));
  uint8_t buf[16];
  ASSERT_EQ(tap.read(buf, sizeof buf, 5000), 3);
  const auto got = tap.takeBytes();
  ASSERT_EQ(got.size(), 2u);
  EXPECT_TRUE(got[0].to_device);
  EXPECT_EQ(got[0].data, estop);
  EXPECT_FALSE(got[1].to_device);
  EXPECT_EQ(got[1].data, std::vector<uint8_t>(reply, reply + 3));
  EXPECT_LE(got[0].t, got[1].t);
  EXPECT_TRUE(tap.takeBytes().empty());  // taken once
  EXPECT_EQ(tap.commandsSent(), 1u);     // and the command decoded for the panel
}

TEST(LinkTap, BytesNobodyTakesAreBoundedAndCounted) {
  auto [a, b] = dev::makeLoopback();
  console::LinkTap tap(*a, /*keep_bytes=*/true, 4096, /*max_kept=*/100);
  const std::vector<uint8_t> chunk(30, 0x55);
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(tap.write(chunk.data(), chunk.size()));
  const auto got = tap.takeBytes();
  size_t kept = 0;
  for (const auto& g : got) kept += g.data.size();
  EXPECT_LE(kept, 100u);
  EXPECT_EQ(kept + tap.bytesDropped(), 300u);
}

TEST(LinkTap, KeepsNothingWhenNotAsked) {
  auto [a, b] = dev::makeLoopback();
  console::LinkTap tap(*a);
  const std::vector<uint8_t> pulse = dev::arcos::command(dev::arcos::kPulse);
  ASSERT_TRUE(tap.write(pulse.data(), pulse.size()));
  EXPECT_TRUE(tap.takeBytes().empty());
  EXPECT_EQ(tap.commandsSent(), 1u);
}

}  // namespace
