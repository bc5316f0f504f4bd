// The message bus: subscribers get what matches their prefixes, in order; a full queue drops its
// oldest droppable message and counts it per topic; reliable messages are never dropped; a
// publisher never waits; a closed subscription drains what it holds and takes nothing new.
#include <gtest/gtest.h>

#include <thread>

#include "bus/bus.h"

namespace waymark::bus {
namespace {

TEST(Bus, FramesDropOldestFirstCommandsNeverAndPublishersNeverWait) {
  Bus b;
  auto s = b.subscribe({"/cam", "/cmd"}, 3);
  EXPECT_TRUE(b.wanted("/cam/image_raw"));
  EXPECT_FALSE(b.wanted("/scan"));
  for (int i = 0; i < 5; ++i) b.publish("/cam/image_raw", 100 + i, i);
  b.publish("/cmd/estop", 200, std::string("stop"), Delivery::kReliable);
  b.publish("/scan", 300, 1.5);  // not subscribed
  for (int i = 5; i < 8; ++i) b.publish("/cam/image_raw", 100 + i, i);
  // Capacity 3 frames: the reliable E-STOP stays besides them; the frames kept are the newest.
  EXPECT_EQ(s->depth(), 4u);
  EXPECT_EQ(s->droppedByTopic().at("/cam/image_raw"), 5u);
  EXPECT_EQ(s->dropped(), 5u);
  std::vector<std::string> got;
  Message m;
  while (s->wait(m, 0)) {
    if (const int* i = m.as<int>()) got.push_back(std::to_string(*i));
    if (const std::string* t = m.as<std::string>()) got.push_back(*t);
    EXPECT_EQ(m.as<double>(), nullptr);
  }
  EXPECT_EQ(got, (std::vector<std::string>{"stop", "5", "6", "7"}));
  // Reliable messages are queued past the capacity, and frames still get their room.
  for (int i = 0; i < 10; ++i) b.publish("/cmd/teleop", i, i, Delivery::kReliable);
  for (int i = 0; i < 3; ++i) b.publish("/cam/image_raw", 500 + i, i);
  EXPECT_EQ(s->depth(), 13u);
  EXPECT_EQ(s->dropped(), 5u);
}

// A panel's view is a topic's latest value: a subscriber holds one per topic, the newest, with
// no drop counted and no room taken from the frames.
TEST(Bus, AStateTopicKeepsItsNewestValueOnlyAndTakesNoRoom) {
  Bus b;
  auto s = b.subscribe({"/"}, 2);
  for (int i = 0; i < 5; ++i) b.publish("/view/camera", i, i, Delivery::kState);
  b.publish("/cam/image_raw", 10, 1.5);
  b.publish("/view/robot", 11, std::string("connected"), Delivery::kState);
  b.publish("/cam/image_raw", 12, 2.5);
  b.publish("/view/camera", 13, 99, Delivery::kState);
  EXPECT_EQ(s->depth(), 4u);
  EXPECT_EQ(s->dropped(), 0u);
  std::vector<std::string> got;
  Message m;
  while (s->wait(m, 0)) got.push_back(m.topic + "@" + std::to_string(m.stamp_ns));
  // The replaced value goes; the new one queues behind what came before it.
  EXPECT_EQ(got, (std::vector<std::string>{"/cam/image_raw@10", "/view/robot@11",
                                           "/cam/image_raw@12", "/view/camera@13"}));
  // A subscriber of the streams only (a recorder) neither gets the views nor makes them wanted.
  b.unsubscribe(s);
  auto streams = b.subscribe({"/"}, 2, false);
  EXPECT_TRUE(b.wanted("/view/camera"));
  EXPECT_FALSE(b.wanted("/view/camera", Delivery::kState));
  b.publish("/view/camera", 14, 1, Delivery::kState);
  b.publish("/cam/image_raw", 15, 3.5);
  EXPECT_EQ(streams->depth(), 1u);
}

TEST(Bus, AClosedSubscriptionDrainsAndTakesNothingNew) {
  Bus b;
  auto s = b.subscribe({"/"}, 100);
  b.publish("/a", 1, 1);
  b.publish("/b", 2, 2);
  b.unsubscribe(s);
  b.publish("/a", 3, 3);
  Message m;
  ASSERT_TRUE(s->wait(m, 0.01));
  EXPECT_EQ(m.topic, "/a");
  ASSERT_TRUE(s->wait(m, 0.01));
  EXPECT_EQ(m.topic, "/b");
  EXPECT_FALSE(s->wait(m, 0.01));
  EXPECT_FALSE(b.wanted("/a"));
}

TEST(Bus, ASubscriberOnAnotherThreadGetsEveryMessageInOrder) {
  Bus b;
  auto s = b.subscribe({"/"}, 1 << 20);
  std::vector<int> got;
  std::thread t([&] {
    Message m;
    while (s->wait(m, 1.0)) {
      got.push_back(*m.as<int>());
      if (got.size() == 10000) break;
    }
  });
  for (int i = 0; i < 10000; ++i) b.publish("/n", i, i);
  t.join();
  ASSERT_EQ(got.size(), 10000u);
  for (int i = 0; i < 10000; ++i) ASSERT_EQ(got[i], i);
}

}  // namespace
}  // namespace waymark::bus
