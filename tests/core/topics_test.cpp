// The topic registry (bus/topics.h): every name is spelled there and nowhere else in app/ and
// core/, every payload on the bus has one topic and an encoder, every channel a session writes
// is registered with the schema it is written with, and the command kinds keep their recorded
// names.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "bus/topics.h"
#include "record/ros_msgs.h"
#include "record/session_writer.h"

namespace waymark::bus {
namespace {

// ---- The grep: no topic name outside bus/topics.h -----------------------------------------------

struct Literal {
  int line;
  std::string text;
};

// The string literals of C++ source, comments left out (raw strings taken whole; escapes kept as
// written, which no topic name has).
std::vector<Literal> stringLiterals(const std::string& src) {
  std::vector<Literal> out;
  int line = 1;
  for (size_t i = 0; i < src.size(); ++i) {
    const char c = src[i];
    if (c == '\n') ++line;
    if (c == '/' && i + 1 < src.size() && src[i + 1] == '/') {
      while (i < src.size() && src[i] != '\n') ++i;
      ++line;
    } else if (c == '/' && i + 1 < src.size() && src[i + 1] == '*') {
      for (i += 2; i + 1 < src.size() && !(src[i] == '*' && src[i + 1] == '/'); ++i)
        line += src[i] == '\n';
      ++i;
    } else if (c == '\'') {
      for (++i; i < src.size() && src[i] != '\''; ++i) i += src[i] == '\\';
    } else if (c == 'R' && i + 1 < src.size() && src[i + 1] == '"') {
      const size_t open = src.find('(', i);
      const std::string end = ")" + src.substr(i + 2, open - i - 2) + "\"";
      const size_t close = src.find(end, open);
      out.push_back({line, src.substr(open + 1, close - open - 1)});
      for (size_t k = i; k < close; ++k) line += src[k] == '\n';
      i = close + end.size() - 1;
    } else if (c == '"') {
      std::string text;
      for (++i; i < src.size() && src[i] != '"'; ++i) {
        if (src[i] == '\\' && i + 1 < src.size()) text += src[i++];
        text += src[i];
      }
      out.push_back({line, text});
    }
  }
  return out;
}

// A literal names a topic when it is a registered name or one of the agent's services, a camera's
// registered topic
// ("/ceiling_camera/image_raw"), the piece that follows a camera's name ("/image_raw"), or the
// views' prefix.
bool namesTopic(const std::string& s) {
  if (s.empty() || s[0] != '/') return false;
  if (findTopic(s) || s == kViewPrefix) return true;
  for (const char* service : kServices)
    if (s == service) return true;
  for (const TopicInfo& t : registeredTopics())
    if (t.per_camera && s == t.name) return true;
  return false;
}

std::vector<std::string> topicLiteralsIn(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  std::vector<std::string> found;
  for (const Literal& l : stringLiterals(ss.str()))
    if (namesTopic(l.text))
      found.push_back(path + ":" + std::to_string(l.line) + ": \"" + l.text + "\"");
  return found;
}

TEST(TopicNames, TheDetectorSeesLiteralsInCodeAndNotInComments) {
  const std::string src =
      "// \"/scan\" in a comment\n"
      "/* \"/odom\" in a block */ auto a = \"/scan\";\n"
      "auto b = \"/\" + camera + \"/image_raw\"; char q = '\"';\n"
      "auto c = R\"x(/tf_static)x\"; auto d = \"/dev/ttyUSB0\"; auto e = "
      "\"/front_camera/codes\"; auto f = \"/motors/enable\";\n";
  std::vector<std::string> named;
  for (const Literal& l : stringLiterals(src))
    if (namesTopic(l.text)) named.push_back(std::to_string(l.line) + l.text);
  EXPECT_EQ(named, (std::vector<std::string>{"2/scan", "3/image_raw", "4/tf_static",
                                             "4/front_camera/codes", "4/motors/enable"}));
}

TEST(TopicNames, NoTopicNameIsSpelledOutsideTopicsH) {
  namespace fs = std::filesystem;
  const fs::path root = WAYMARK_SOURCE_DIR;
  std::vector<std::string> found;
  int files = 0;
  for (const char* dir : {"app", "core"})
    for (const auto& e : fs::recursive_directory_iterator(root / dir)) {
      const std::string ext = e.path().extension().string();
      if (!e.is_regular_file() || (ext != ".cpp" && ext != ".h")) continue;
      if (e.path() == root / "core/bus/topics.h") continue;
      ++files;
      for (const std::string& f : topicLiteralsIn(e.path().string())) found.push_back(f);
    }
  EXPECT_GT(files, 100);
  std::string list;
  for (const std::string& f : found) list += "  " + f + "\n";
  EXPECT_TRUE(found.empty()) << found.size()
                             << " topic names spelled outside core/bus/topics.h (take them from "
                             << "there):\n"
                             << list;
}

// ---- The registry -------------------------------------------------------------------------------

TEST(TopicRegistry, NamesAndPayloadsAreEachRegisteredOnce) {
  std::set<std::string> names;
  std::set<std::string> payloads;
  for (const TopicInfo& t : registeredTopics()) {
    EXPECT_TRUE(names.insert(std::string(t.per_camera ? "camera:" : "") + t.name).second) << t.name;
    EXPECT_EQ(t.name[0], '/') << t.name;
    if (t.payload) {
      EXPECT_TRUE(payloads.insert(t.payload->name()).second) << t.name << " " << t.payload_name;
    }
    // A console view is the console's latest value, never recorded; everything else is.
    EXPECT_EQ(t.delivery == Delivery::kState, std::string(t.ros_type).empty()) << t.name;
  }
  EXPECT_EQ(topicOfPayload(typeid(LaserScan))->name, std::string("/scan"));
  EXPECT_EQ(topicOfPayload(typeid(int)), nullptr);
  EXPECT_EQ(findTopic("/front_camera/image_raw/compressed"), findTopic("/x/image_raw/compressed"));
  EXPECT_EQ(findTopic("/image_raw"), nullptr);  // a camera's topic needs the camera
  EXPECT_EQ(kImage.on("ceiling_camera"), "/ceiling_camera/image_raw");
  EXPECT_EQ(kScan.on("ceiling_camera"), "/scan");
}

TEST(TopicRegistry, EveryPayloadOnTheBusHasAnEncoder) {
  for (const TopicInfo& t : registeredTopics()) {
    if (t.payload) {
      EXPECT_TRUE(rec::writesPayload(*t.payload)) << t.name << " " << t.payload_name;
    }
  }
  EXPECT_FALSE(rec::writesPayload(typeid(WireOnly)));
}

// Every topic the session writes, with the schema it writes it with.
class SchemaSink : public rec::RosSink {
 public:
  std::map<std::string, std::string> schemas;
  Status put(const std::string& topic, const rec::RosType& type, uint64_t, std::vector<uint8_t>,
             const std::map<std::string, std::string>&) override {
    schemas[topic] = type.name;
    return Status::ok();
  }
};

template <class T>
Status write(rec::SessionWriter& s, const Topic<T>& t, T value) {
  Message m;
  m.topic = t.on("ceiling_camera");
  m.stamp_ns = 1000;
  m.delivery = t.delivery;
  m.type = &typeid(T);
  m.payload = std::make_shared<const T>(std::move(value));
  return rec::writeBusMessage(s, m);
}

TEST(TopicRegistry, EveryChannelASessionWritesIsRegisteredWithItsSchema) {
  SchemaSink sink;
  rec::SessionWriter s(sink);
  loc::CameraInfo info;
  info.width = 8;
  info.height = 8;
  const cv::Mat image(8, 8, CV_8UC1, cv::Scalar(128));
  map::Scan scan;
  scan.ranges_m = {1, 2, 3};
  ASSERT_TRUE(write(s, kImage, CameraFrame{"ceiling_camera", image, info}));
  ASSERT_TRUE(write(s, kCodes, DecodedCodes{"ceiling_camera", 1.0, {}, "default"}));
  ASSERT_TRUE(write(s, kCodePose, CodePose{"ceiling_camera", {}}));
  ASSERT_TRUE(write(s, kScan, LaserScan{scan, 0.02, 5.6, 0.1}));
  ASSERT_TRUE(write(s, kOdom, Odometry{}));
  ASSERT_TRUE(write(s, kPose, FusedPose{}));
  ASSERT_TRUE(write(s, kMap, MapUpdate{map::OccupancyGrid()}));
  ASSERT_TRUE(write(s, kPlan, PlanUpdate{{{0, 0}, {1, 1}}}));
  ASSERT_TRUE(write(s, kCmdVel, VelocityCommand{0.1, 0}));
  ASSERT_TRUE(write(s, kGroundTruth, GroundTruth{}));
  ASSERT_TRUE(write(s, kMissionEvents, MissionEvent{}));
  ASSERT_TRUE(write(s, kCommands, OperatorCommand{CommandKind::kTeleop, 0.1, 0}));
  ASSERT_TRUE(write(s, kParameters, ParameterChange{}));
  ASSERT_TRUE(write(s, kRobotLink, LinkBytes{}));
  ASSERT_TRUE(write(s, kLog, LogLine{}));
  ASSERT_TRUE(
      s.latched(1000, {{rec::mountTransform(1000, "laser", {})}, {{"front_camera", info}}}));
  s.setImages({rec::ImageCoding::kPng});
  ASSERT_TRUE(s.frame("front_camera", 1000, image, info));
  std::set<std::string> registered_written;
  for (const auto& [topic, schema] : sink.schemas) {
    const TopicInfo* t = findTopic(topic);
    ASSERT_NE(t, nullptr) << topic << " is written but not registered";
    EXPECT_EQ(schema, t->ros_type) << topic;
    registered_written.insert(t->name);
  }
  // Every recorded topic of the registry but the agent's own (its inputs, control and previews).
  for (const TopicInfo& t : registeredTopics()) {
    const std::string n = t.name;
    const bool agent_only = n == kEstop.name || n == kGoalPose.name || n == kGripper.name ||
                            n == kAgentControl.name || n == kPreviewImage.name ||
                            n == kPreviewCameraInfo.name;
    if (t.delivery != Delivery::kState && !agent_only) {
      EXPECT_TRUE(registered_written.count(n)) << n;
    }
  }
}

TEST(CommandKinds, KeepTheirRecordedNamesBothWays) {
  const std::vector<std::pair<CommandKind, std::string>> kinds = {
      {CommandKind::kTeleop, "teleop"},
      {CommandKind::kStop, "stop"},
      {CommandKind::kEstop, "estop"},
      {CommandKind::kMotorsOn, "motors_on"},
      {CommandKind::kMotorsOff, "motors_off"},
      {CommandKind::kGripper, "gripper"},
      {CommandKind::kGrasp, "grasp"},
      {CommandKind::kGoal, "goal"},
      {CommandKind::kCancelGoal, "cancel_goal"},
      {CommandKind::kMissionStart, "mission_start"},
      {CommandKind::kMissionDrive, "mission_drive"}};
  for (const auto& [kind, name] : kinds) {
    EXPECT_EQ(commandKindName(kind), name);
    CommandKind back = CommandKind::kStop;
    EXPECT_TRUE(commandKindFromName(name, back)) << name;
    EXPECT_EQ(back, kind) << name;
  }
  CommandKind k = CommandKind::kGoal;
  EXPECT_FALSE(commandKindFromName("Teleop", k));
  EXPECT_EQ(k, CommandKind::kGoal);
  // The name is what the recording carries: a string after the header.
  const auto bytes = rec::encodeOperatorCommand({1, ""}, OperatorCommand{CommandKind::kCancelGoal});
  const std::string wire(bytes.begin(), bytes.end());
  EXPECT_NE(wire.find("cancel_goal"), std::string::npos);
}

// ---- The recorder refuses what no topic registers -----------------------------------------------

struct Unregistered {
  int x = 0;
};

TEST(TopicRegistry, APayloadNoTopicRegistersIsAnErrorNotOk) {
  SchemaSink sink;
  rec::SessionWriter s(sink);
  Message m;
  m.topic = "/somewhere";
  m.type = &typeid(Unregistered);
  m.payload = std::make_shared<const Unregistered>();
  const Status st = rec::writeBusMessage(s, m);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.text().find("Unregistered"), std::string::npos) << st.text();
  EXPECT_NE(st.text().find("no topic of bus/topics.h registers"), std::string::npos) << st.text();
  EXPECT_TRUE(sink.schemas.empty());
}

}  // namespace
}  // namespace waymark::bus
