// MCAP recordings: what is written is read back, seeking goes by the index, and damage (a killed
// recorder, bit flips in a chunk, a full disk) loses only what it must, with a clear message.
// (Waymark's reader on Waymark's writer proves the round trip only; tests/interop reads the same
// files with the reference TypeScript implementation.)
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <csignal>
#include <fstream>
#include <thread>

#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "record/cdr.h"
#include "record/mcap_reader.h"
#include "record/mcap_writer.h"
#include "record/png_encoder.h"
#include "record/recorder.h"
#include "record/recover.h"
#include "record/ros_msgs.h"
#include "record/session_writer.h"

namespace waymark::rec {
namespace {

cv::Mat frame(int k) {
  cv::Mat m(48, 64, CV_8U);
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x)
      m.at<uint8_t>(y, x) = static_cast<uint8_t>((x * 7 + y * 3 + k * 11) & 0xFF);
  return m;
}

// 300 frames at 30 Hz and 100 scans at 10 Hz, in chunks of about 64 KiB.
std::string writeSession(const std::string& name, Compression c) {
  const std::string path = testing::TempDir() + "/" + name;
  McapWriter w;
  McapWriterOptions o;
  o.compression = c;
  o.chunk_bytes = 64 << 10;
  EXPECT_TRUE(w.open(path, o));
  SessionWriter s(w);
  loc::CameraInfo info;
  info.width = 64;
  info.height = 48;
  for (int k = 0; k < 300; ++k) {
    const uint64_t t = 1000000000ull + k * 33333333ull;
    EXPECT_TRUE(s.frame("ceiling_camera", t, frame(k), info));
    if (k % 3 == 0) {
      map::Scan scan;
      scan.angle_min = -2;
      scan.angle_increment = 0.01;
      scan.ranges_m.assign(400, static_cast<float>(1.0 + k * 0.001));
      EXPECT_TRUE(s.scan(t, scan, 0.02, 5.6, 0.1));
    }
  }
  EXPECT_TRUE(w.close());
  return path;
}

TEST(Mcap, WhatIsWrittenIsReadBackAndSeekingUsesTheIndex) {
  for (Compression c : {Compression::kZstd, Compression::kLz4, Compression::kNone}) {
    const std::string path = writeSession(std::string("s_") + compressionName(c) + ".mcap", c);
    McapReader r;
    ASSERT_TRUE(r.open(path));
    EXPECT_TRUE(r.indexed());
    EXPECT_TRUE(r.problems().empty());
    EXPECT_EQ(r.profile(), "ros2");
    const uint16_t img = r.channelOf("/ceiling_camera/image_raw"), scan = r.channelOf("/scan");
    ASSERT_NE(img, 0);
    ASSERT_NE(scan, 0);
    EXPECT_EQ(r.statistics().channel_message_counts.at(img), 300u);
    EXPECT_EQ(r.statistics().channel_message_counts.at(scan), 100u);
    EXPECT_EQ(r.statistics().message_count, 700u);  // + 300 camera_info
    EXPECT_GT(r.chunks().size(), 5u);
    EXPECT_EQ(r.schemas().at(r.channels().at(img).schema_id).name, "sensor_msgs/msg/Image");
    int n = 0;
    bool pixels_equal = true;
    ASSERT_TRUE(r.readMessages(
        [&](const McapMessage& m) {
          Header h;
          cv::Mat g;
          EXPECT_TRUE(decodeImage(m.data.data(), m.data.size(), h, g));
          pixels_equal =
              pixels_equal && cv::countNonZero(g != frame(n)) == 0 && h.stamp_ns == m.log_time;
          ++n;
          return true;
        },
        0, UINT64_MAX, {img}));
    EXPECT_EQ(n, 300);
    EXPECT_TRUE(pixels_equal);
    // Seek to frame 200 by time.
    McapMessage m;
    ASSERT_TRUE(r.seek(img, 1000000000ull + 200 * 33333333ull - 1000, m));
    EXPECT_EQ(m.sequence, 200u);
    ASSERT_TRUE(r.seek(scan, 1000000000ull + 150 * 33333333ull, m));
    LaserScan ls;
    ASSERT_TRUE(decodeLaserScan(m.data.data(), m.data.size(), ls));
    EXPECT_EQ(ls.ranges.size(), 400u);
    EXPECT_NEAR(ls.ranges[0], 1.15, 1e-5);  // the scan of frame 150
  }
}

TEST(Mcap, ACutShortRecordingIsReadUpToItsLastCompleteChunk) {
  const std::string whole = writeSession("whole.mcap", Compression::kZstd);
  std::ifstream in(whole, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  McapReader full;
  ASSERT_TRUE(full.open(whole));
  // Cut in the middle of the fourth chunk: as a SIGKILL during a write leaves it.
  const ChunkIndex& c3 = full.chunks()[3];
  const std::string cut = testing::TempDir() + "/cut.mcap";
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, c3.chunk_offset + c3.chunk_length / 2);
  McapReader r;
  ASSERT_TRUE(r.open(cut));
  EXPECT_FALSE(r.indexed());
  EXPECT_EQ(r.chunks().size(), 3u);
  EXPECT_EQ(r.lostBytes(), c3.chunk_length / 2);
  ASSERT_FALSE(r.problems().empty());
  EXPECT_NE(r.problems()[0].find("cut short"), std::string::npos);
  // Every frame of the first three chunks is there, in order, with none missing.
  int frames = 0;
  uint32_t last_seq = 0;
  const uint16_t img = r.channelOf("/ceiling_camera/image_raw");
  ASSERT_NE(img, 0);
  EXPECT_TRUE(r.readMessages(
      [&](const McapMessage& m) {
        EXPECT_EQ(m.sequence, static_cast<uint32_t>(frames));
        last_seq = m.sequence;
        ++frames;
        return true;
      },
      0, UINT64_MAX, {img}));
  EXPECT_GT(frames, 0);
  EXPECT_EQ(r.statistics().channel_message_counts.at(img), static_cast<uint64_t>(frames));
  EXPECT_LT(last_seq, 300u);
}

TEST(Mcap, ABitFlipInAChunkIsReportedAndTheOtherChunksAreStillRead) {
  const std::string path = writeSession("flip.mcap", Compression::kNone);
  McapReader clean;
  ASSERT_TRUE(clean.open(path));
  const ChunkIndex c2 = clean.chunks()[2];
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(static_cast<std::streamoff>(c2.chunk_offset + c2.chunk_length - 100));
  char b = 0;
  f.read(&b, 1);
  b ^= 0x10;
  f.seekp(static_cast<std::streamoff>(c2.chunk_offset + c2.chunk_length - 100));
  f.write(&b, 1);
  f.close();
  McapReader r;
  ASSERT_TRUE(r.open(path));
  EXPECT_TRUE(r.indexed());  // the summary is intact
  uint64_t n = 0;
  ASSERT_TRUE(r.readMessages([&](const McapMessage&) { return ++n, true; }));
  ASSERT_EQ(r.problems().size(), 1u);
  EXPECT_EQ(r.problems()[0], "chunk at byte " + std::to_string(c2.chunk_offset) + ": CRC mismatch");
  // Only the damaged chunk's messages are missing.
  const uint64_t lost = clean.statistics().message_count - n;
  EXPECT_GT(lost, 0u);
  EXPECT_LT(lost, clean.statistics().message_count / 3);
}

TEST(Mcap, AFullDiskStopsTheRecordingWithAClearMessage) {
  // A disk that is full from the start: the recording does not begin, and says why.
  McapWriter full;
  const Status at_open = full.open("/dev/full");
  ASSERT_FALSE(at_open);
  EXPECT_EQ(at_open.text(), "/dev/full: recording stopped: the disk is full");
  // A disk that fills mid-run (a file-size limit stands in for it): the writer stops with the
  // operating system's reason, later writes return it, and what was written before stays readable.
  const std::string path = testing::TempDir() + "/filled.mcap";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    signal(SIGXFSZ, SIG_IGN);
    rlimit lim{200000, 200000};
    setrlimit(RLIMIT_FSIZE, &lim);
    McapWriter w;
    McapWriterOptions o;
    o.compression = Compression::kNone;
    o.chunk_bytes = 16 << 10;
    if (!w.open(path, o)) _exit(3);
    SessionWriter s(w);
    loc::CameraInfo info;
    Status st;
    int k = 0;
    for (; k < 1000 && st; ++k) st = s.frame("ceiling_camera", 1000 + k, frame(k), info);
    const bool stays_stopped = !s.frame("ceiling_camera", 99999, frame(0), info);
    const bool reason =
        st.code() == StatusCode::kIoError && st.message().rfind("recording stopped: ", 0) == 0;
    _exit(!st && k < 1000 && stays_stopped && reason ? 0 : 5);
  }
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  McapReader r;
  ASSERT_TRUE(r.open(path));
  EXPECT_FALSE(r.indexed());
  EXPECT_GE(r.chunks().size(), 5u);
  int n = 0;
  // A file cut short: its torn end is an error; the messages before it are what counts.
  static_cast<void>(r.readMessages([&](const McapMessage&) { return ++n, true; }));
  EXPECT_GT(n, 50);
}

TEST(Mcap, ARecorderKilledMidRunLeavesAReadableFile) {
  const std::string path = testing::TempDir() + "/killed.mcap";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {  // the recorder: frames at 100 Hz until killed, chunks closed every 0.2 s
    McapWriter w;
    McapWriterOptions o;
    o.chunk_seconds = 0.2;
    if (!w.open(path, o)) _exit(3);
    SessionWriter s(w);
    loc::CameraInfo info;
    for (uint64_t k = 0;; ++k) {
      if (!s.frame("ceiling_camera", k * 10000000ull, frame(static_cast<int>(k)), info)) _exit(4);
      static_cast<void>(w.poll());  // (the child is killed mid-write: nothing to tell)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  McapReader r;
  ASSERT_TRUE(r.open(path));
  EXPECT_FALSE(r.indexed());
  const uint16_t img = r.channelOf("/ceiling_camera/image_raw");
  ASSERT_NE(img, 0);
  // About 1.3 s of frames were closed into chunks; at most the last 0.2 s are lost.
  int n = 0;
  // As above: the torn end is an error; the messages before it are what counts.
  static_cast<void>(r.readMessages(
      [&](const McapMessage& m) {
        EXPECT_EQ(m.sequence, static_cast<uint32_t>(n));
        ++n;
        return true;
      },
      0, UINT64_MAX, {img}));
  EXPECT_GE(n, 50);
  EXPECT_GE(r.chunks().size(), 3u);
}

// Waits for the recorder to have written `n` messages, or to stop; no wall-clock window: the
// bound only keeps a broken recorder from hanging the suite.
bool waitFor(const Recorder& r, uint64_t n) {
  for (int i = 0; i < 60000; ++i) {
    const RecorderStats s = r.stats();
    if (s.messages >= n || !s.error.empty()) return s.messages >= n;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

loc::CameraInfo smallInfo() {
  loc::CameraInfo info;
  info.width = 64;
  info.height = 48;
  info.fx = info.fy = 100;
  return info;
}

TEST(Recorder, CountsWhatTheFileHoldsAndStartsWithTheLatchedTopics) {
  bus::Bus bus;
  Recorder rec(bus);
  RecorderOptions o;
  o.min_free_bytes = 0;
  o.latched.static_tf = {mountTransform(1, "laser", {0.15, 0, 0.3, 0, 0, 0})};
  o.latched.cameras = {{"ceiling_camera", smallInfo()}};
  const std::string path = testing::TempDir() + "/recorder_counts.mcap";
  ASSERT_TRUE(rec.start(path, o));
  // A frame is two messages (camera_info, the png frame), odometry two (/odom, /tf).
  for (int k = 0; k < 20; ++k) {
    bus.publish(bus::imageTopic("ceiling_camera"), 2000000000ull + k * 1000000ull,
                bus::CameraFrame{"ceiling_camera", frame(k), smallInfo()},
                bus::Delivery::kReliable);
    bus.publish(bus::kOdomTopic, 2000000000ull + k * 1000000ull,
                bus::Odometry{{0.1 * k, 0, 0}, 0.2, 0}, bus::Delivery::kReliable);
  }
  ASSERT_TRUE(waitFor(rec, 2 + 20 * 4));
  ASSERT_TRUE(rec.stop());
  const RecorderStats s = rec.stats();
  EXPECT_EQ(s.messages, 2u + 20 * 4);
  EXPECT_EQ(s.images, "png");
  McapReader r;
  ASSERT_TRUE(r.open(path));
  EXPECT_EQ(r.statistics().message_count, s.messages);
  // The first two messages are the latched ones; the frames are png and lossless.
  std::vector<std::string> order;
  int frames = 0;
  ASSERT_TRUE(r.readMessages([&](const McapMessage& m) {
    order.push_back(r.channels().at(m.channel_id).topic);
    if (order.back() == "/ceiling_camera/image_raw/compressed") {
      Header h;
      cv::Mat img;
      EXPECT_TRUE(decodeCompressedImage(m.data.data(), m.data.size(), h, img));
      EXPECT_EQ(cv::norm(img, frame(frames), cv::NORM_INF), 0) << "frame " << frames;
      ++frames;
    }
    return true;
  }));
  ASSERT_GE(order.size(), 2u);
  EXPECT_EQ(order[0], "/tf_static");
  EXPECT_EQ(order[1], "/ceiling_camera/camera_info");
  EXPECT_EQ(frames, 20);
}

// A payload of a type no topic registers (a module that published without registering its
// topic in bus/topics.h) is refused, with the type named, not silently left out of the file.
struct NotATopicsPayload {
  int x = 0;
};

TEST(Recorder, RefusesAPayloadTypeNoTopicRegisters) {
  bus::Bus bus;
  Recorder rec(bus);
  RecorderOptions o;
  o.min_free_bytes = 0;
  const std::string path = testing::TempDir() + "/recorder_unregistered.mcap";
  ASSERT_TRUE(rec.start(path, o));
  bus.publish(bus::kOdom, 2000000000ull, bus::Odometry{{0.1, 0, 0}, 0.2, 0});
  bus.publish("/not/registered", 2000000001ull, NotATopicsPayload{7}, bus::Delivery::kReliable);
  for (int i = 0; i < 60000 && rec.stats().error.empty(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const RecorderStats s = rec.stats();
  EXPECT_FALSE(s.active);
  EXPECT_NE(s.error.find("NotATopicsPayload"), std::string::npos) << s.error;
  EXPECT_NE(s.error.find("no topic of bus/topics.h registers"), std::string::npos) << s.error;
  EXPECT_NE(s.error.find("/not/registered"), std::string::npos) << s.error;
  (void)rec.stop();
  // What came before it is in the file, whole.
  McapReader r;
  ASSERT_TRUE(r.open(path));
  EXPECT_EQ(r.statistics().message_count, 2u);  // /odom and its /tf
}

TEST(Recorder, StopsCleanlyBelowTheFreeSpaceMarginOnASmallFilesystem) {
  if (::geteuid() != 0) GTEST_SKIP() << "mounting a 16 MB tmpfs needs root (CI runs as root)";
  char dir_template[] = "/tmp/waymark-small-XXXXXX";
  ASSERT_NE(::mkdtemp(dir_template), nullptr);
  const std::string dir = dir_template;
  if (::mount("tmpfs", dir.c_str(), "tmpfs", 0, "size=16m") != 0) {
    ::rmdir(dir.c_str());
    GTEST_SKIP() << "cannot mount a tmpfs here: " << std::strerror(errno);
  }
  bus::Bus bus;
  Recorder rec(bus);
  RecorderOptions o;
  o.images.coding = ImageCoding::kRaw;
  o.mcap.chunk_bytes = 1 << 20;
  o.mcap.compression = Compression::kNone;
  o.min_free_bytes = 6u << 20;
  const std::string path = dir + "/full.mcap";
  ASSERT_TRUE(rec.start(path, o));
  // Noise frames (300 kB each, incompressible) until the recorder stops itself: 16 MB hold ~50.
  cv::Mat noise(480, 640, CV_8U);
  cv::RNG rng(1);
  uint64_t published = 0;
  for (int k = 0; k < 200 && rec.stats().error.empty(); ++k) {
    rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
    bus.publish(bus::imageTopic("ceiling_camera"), 1000000000ull + k * 33333333ull,
                bus::CameraFrame{"ceiling_camera", noise.clone(), smallInfo()},
                bus::Delivery::kReliable);
    published += 2;
    waitFor(rec, published);
  }
  const RecorderStats s = rec.stats();
  EXPECT_FALSE(s.active);
  EXPECT_NE(s.error.find("free on the disk, below the margin of 6 MB"), std::string::npos)
      << s.error;
  EXPECT_TRUE(s.free_known);
  (void)rec.stop();
  McapReader r;
  ASSERT_TRUE(r.open(path));
  EXPECT_TRUE(r.indexed()) << "every chunk closed, the summary written";
  EXPECT_TRUE(r.problems().empty());
  EXPECT_EQ(r.statistics().message_count, rec.stats().messages);
  EXPECT_GT(r.statistics().message_count, 20u);
  // Starting again on the same disk is refused, and creates nothing.
  EXPECT_FALSE(rec.start(dir + "/again.mcap", o));
  EXPECT_NE(::access((dir + "/again.mcap").c_str(), F_OK), 0);
  ::umount(dir.c_str());
  ::rmdir(dir.c_str());
}

TEST(Images, RecordingModesParseAndPngIsLossless) {
  ImageRecording r;
  EXPECT_TRUE(parseImageRecording("jpeg:75", r));
  EXPECT_EQ(r.coding, ImageCoding::kJpeg);
  EXPECT_EQ(r.jpeg_quality, 75);
  EXPECT_EQ(imageRecordingName(r), "jpeg:75");
  for (const char* bad : {"jpeg:0", "jpeg:101", "jpeg:", "jpeg75", "gif", "PNG", ""})
    EXPECT_FALSE(parseImageRecording(bad, r)) << bad;
  EXPECT_TRUE(parseImageRecording("png", r));
  cv::Mat bgr(30, 40, CV_8UC3);
  cv::randu(bgr, 0, 256);
  Header h;
  cv::Mat back;
  const std::vector<uint8_t> msg = encodeCompressedImage({5, "front_camera_optical_frame"}, bgr, r);
  ASSERT_TRUE(decodeCompressedImage(msg.data(), msg.size(), h, back));
  EXPECT_EQ(h.frame_id, "front_camera_optical_frame");
  EXPECT_EQ(cv::norm(back, bgr, cv::NORM_INF), 0);
}

TEST(Images, EveryPngFilterIsLosslessAndTheAverageFilterIsTheRecordersChoice) {
  // A camera-like frame: a light ramp under noise, grey and colour, with an odd width.
  cv::Mat grey(48, 61, CV_8UC1), bgr;
  for (int y = 0; y < grey.rows; ++y)
    for (int x = 0; x < grey.cols; ++x) grey.at<uint8_t>(y, x) = uint8_t(60 + 2 * x + y);
  cv::Mat noise(grey.size(), CV_8UC1);
  cv::randu(noise, 0, 8);
  grey += noise;
  cv::merge(std::vector<cv::Mat>{grey, grey * 0.5, 255 - grey}, bgr);
  for (const cv::Mat& img : {grey, bgr})
    for (PngFilter f : {PngFilter::kNone, PngFilter::kSub, PngFilter::kUp, PngFilter::kAverage,
                        PngFilter::kPaeth, PngFilter::kAdaptive})
      for (bool huffman : {true, false}) {
        const std::vector<uint8_t> bytes = encodePng(img, {f, 1, huffman});
        ASSERT_FALSE(bytes.empty()) << pngFilterName(f);
        // Read by OpenCV's PNG reader, as an image_transport subscriber would.
        const cv::Mat back = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
        ASSERT_EQ(back.type(), img.type()) << pngFilterName(f);
        EXPECT_EQ(cv::norm(back, img, cv::NORM_INF), 0) << pngFilterName(f);
      }
  // Only 8-bit grey and BGR are taken; anything else is refused, not mangled.
  EXPECT_TRUE(encodePng(cv::Mat(4, 4, CV_16UC1, cv::Scalar(3))).empty());
  EXPECT_TRUE(encodePng(cv::Mat(4, 4, CV_8UC4, cv::Scalar(3))).empty());
  EXPECT_TRUE(encodePng(cv::Mat()).empty());
  // The recorder's png is libpng's with the Average filter: the message holds those bytes.
  ImageRecording r;  // png, the default
  const std::vector<uint8_t> msg = encodeCompressedImage({1, "f"}, bgr, r);
  const std::vector<uint8_t> want = encodePng(bgr, {PngFilter::kAverage, r.png_level, true});
  ASSERT_GT(msg.size(), want.size());
  EXPECT_TRUE(std::equal(want.begin(), want.end(), msg.end() - long(want.size())));
  // A frame that is neither mono8 nor bgr8 is refused (its format could not be named).
  EXPECT_TRUE(encodeCompressedImage({1, "f"}, cv::Mat(8, 8, CV_8UC4, cv::Scalar(1)), r).empty());
  EXPECT_TRUE(encodeCompressedImage({1, "f"}, cv::Mat(8, 8, CV_16UC1, cv::Scalar(1)), r).empty());
}

TEST(Images, JpegFramesUseOptimizedHuffmanTablesWithTheBaselinesPixels) {
  cv::Mat bgr(64, 80, CV_8UC3);
  cv::randu(bgr, 0, 256);
  cv::GaussianBlur(bgr, bgr, {5, 5}, 1.5);
  ImageRecording r;
  ASSERT_TRUE(parseImageRecording("jpeg:90", r));
  Header h;
  cv::Mat ours, baseline;
  const std::vector<uint8_t> msg = encodeCompressedImage({1, "f"}, bgr, r);
  ASSERT_TRUE(decodeCompressedImage(msg.data(), msg.size(), h, ours));
  std::vector<uint8_t> base;
  ASSERT_TRUE(cv::imencode(".jpg", bgr, base, {cv::IMWRITE_JPEG_QUALITY, 90}));
  baseline = cv::imdecode(base, cv::IMREAD_UNCHANGED);
  EXPECT_EQ(cv::norm(ours, baseline, cv::NORM_INF), 0);  // the same coefficients
  EXPECT_LT(msg.size(), base.size());                    // in fewer bytes, header and all
}

TEST(Recover, ACutFileIsRewrittenWholeWithEveryCompleteChunksMessages) {
  const std::string path = writeSession("to_cut.mcap", Compression::kZstd);
  McapReader whole;
  ASSERT_TRUE(whole.open(path));
  // Cut inside the 4th chunk: the first three survive.
  const ChunkIndex& c3 = whole.chunks().at(3);
  std::ifstream in(path, std::ios::binary);
  std::vector<char> bytes(c3.chunk_offset + c3.chunk_length / 2);
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  const std::string cut = testing::TempDir() + "/to_cut_short.mcap",
                    out = testing::TempDir() + "/recovered.mcap";
  std::ofstream(cut, std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  // What the first three chunks hold, by their message indexes' entries (read off the scan).
  McapReader scanned;
  ASSERT_TRUE(scanned.open(cut));
  ASSERT_EQ(scanned.chunks().size(), 3u);
  uint64_t want = 0;
  ASSERT_TRUE(scanned.readMessages([&](const McapMessage&) { return ++want, true; }));
  ASSERT_GT(want, 0u);
  ASSERT_LT(want, whole.statistics().message_count);
  RecoverReport rep;
  ASSERT_TRUE(recoverMcap(cut, out, rep));
  EXPECT_FALSE(rep.was_indexed);
  EXPECT_EQ(rep.messages, want);
  McapReader r;
  ASSERT_TRUE(r.open(out));
  EXPECT_TRUE(r.indexed());
  EXPECT_EQ(r.statistics().message_count, want);
  EXPECT_EQ(r.channels().at(r.channelOf("/scan")).metadata.count("offered_qos_profiles"), 1u);
  EXPECT_FALSE(recoverMcap(out, out, rep)) << "never over its own input";
}

TEST(Cdr, PrimitivesAreAlignedFromTheEndOfTheEncapsulationHeader) {
  CdrWriter w;
  w.u8(1);
  w.f64(2.5);
  w.str("ab");
  w.u16(7);
  const std::vector<uint8_t>& b = w.data();
  ASSERT_EQ(b.size(), 4u + 1 + 7 + 8 + 4 + 3 + 1 + 2);
  EXPECT_EQ(b[0], 0x00);
  EXPECT_EQ(b[1], 0x01);
  EXPECT_EQ(b[4], 1);
  EXPECT_EQ(b[12 + 7], 0x40);  // 2.5 = 0x4004000000000000, little endian
  CdrReader r(b.data(), b.size());
  EXPECT_EQ(r.u8(), 1);
  EXPECT_EQ(r.f64(), 2.5);
  EXPECT_EQ(r.str(), "ab");
  EXPECT_EQ(r.u16(), 7);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.u32(), 0u);  // past the end
  EXPECT_FALSE(r.ok());
}

}  // namespace
}  // namespace waymark::rec
