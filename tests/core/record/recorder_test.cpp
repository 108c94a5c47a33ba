#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <thread>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <opencv2/videoio.hpp>
#include <opencv2/videoio/registry.hpp>

#include "common/error.h"
#include "drive/accel_stream.h"
#include "drive/annotation_store.h"
#include "drive/csv_table.h"
#include "drive/drive.h"
#include "drive/drive_summary.h"
#include "record/drive_recorder.h"
#include "record/frame_writer.h"
#include "test_support.h"

using namespace digihead;
using digihead::test::runCommand;
using digihead::test::TempDir;

namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

/// A pseudo-terminal pair: the test writes lines to the master, the recorder
/// reads the slave as it would a serial port.
class Pty {
 public:
  Pty() {
    m_master = ::posix_openpt(O_RDWR | O_NOCTTY);
    EXPECT_GE(m_master, 0);
    EXPECT_EQ(::grantpt(m_master), 0);
    EXPECT_EQ(::unlockpt(m_master), 0);
    m_slave = ::ptsname(m_master);
  }
  ~Pty() { ::close(m_master); }
  const std::string& slave() const { return m_slave; }
  void send(const std::string& line) {
    const std::string s = line + "\n";
    ASSERT_EQ(::write(m_master, s.data(), s.size()), static_cast<ssize_t>(s.size()));
  }

 private:
  int m_master = -1;
  std::string m_slave;
};

bool haveGStreamerTestSource() {
  if (!cv::videoio_registry::hasBackend(cv::CAP_GSTREAMER)) return false;
  cv::VideoCapture c("videotestsrc num-buffers=1 ! videoconvert ! appsink", cv::CAP_GSTREAMER);
  return c.isOpened();
}

/// A camera of `frames` frames at 30 fps, 320×240: GStreamer's live test
/// pattern when this OpenCV has GStreamer, else a video file the recorder
/// paces to 30 fps.
std::string testCamera(const TempDir& tmp, int frames) {
  if (haveGStreamerTestSource())
    return "videotestsrc is-live=true num-buffers=" + std::to_string(frames) +
           " ! video/x-raw,width=320,height=240,framerate=30/1 ! videoconvert ! appsink";
  const auto path = tmp / ("camera" + std::to_string(frames) + ".avi");
  cv::VideoWriter w(path.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30, cv::Size(320, 240));
  for (int f = 0; f < frames; ++f) w.write(digihead::test::numberedFrame(f, cv::Size(320, 240)));
  return path.string();
}

bool waitFor(const fs::path& p, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (fs::exists(p)) return true;
    std::this_thread::sleep_for(5ms);
  }
  return false;
}

std::map<int, double> frameTimes(const fs::path& csv) {
  const CsvTable t = CsvTable::read(csv);
  std::map<int, double> out;
  for (std::size_t r = 0; r < t.rowCount(); ++r) out[static_cast<int>(t.integer(r, 0))] = t.number(r, 1);
  return out;
}

}  // namespace

TEST(DriveRecorder, RecordsCameraAndPtyAccelerometerIntoADriveInfoReads) {
  TempDir tmp;
  Pty pty;
  constexpr int kFrames = 36;  // 1.2 s at 30 fps
  RecordParams p;
  p.camera = testCamera(tmp, kFrames);
  p.accel = pty.slave();
  p.out = tmp / "drive";
  DriveRecorder rec(p);
  rec.start();
  ASSERT_TRUE(waitFor(p.out / "frames" / "000000.jpg", 20000ms));
  // 60 samples 4 ms apart, lateral = the sample's number, vertical constant.
  constexpr int kSamples = 60;
  for (int i = 0; i < kSamples; ++i) {
    pty.send(std::to_string(i) + ",9.5");
    if (i == 30) pty.send("garbage line");
    std::this_thread::sleep_for(4ms);
  }
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (rec.stats().running && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(10ms);
  rec.stop();
  const RecordStats s = rec.stats();
  EXPECT_EQ(s.framesCaptured, static_cast<std::size_t>(kFrames));
  EXPECT_EQ(s.framesWritten + s.framesDropped, static_cast<std::size_t>(kFrames));
  EXPECT_EQ(s.accelSamples, static_cast<std::size_t>(kSamples));
  EXPECT_EQ(s.accelMalformedLines, 1u);
  EXPECT_EQ(s.firstMalformedLine, "garbage line");
  EXPECT_EQ(s.endReason, "camera ended");

  // info reads it back.
  const auto r = runCommand(std::string(DIGIHEAD_CLI) + " info --json " + p.out.string());
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames"], kFrames - static_cast<int>(s.framesDropped));
  EXPECT_EQ(j["first_frame"], 0);
  EXPECT_EQ(j["width"], 320);
  EXPECT_EQ(j["height"], 240);
  EXPECT_EQ(j["accel_samples"], kSamples);

  // Every sample is on the frame recorded at or before it: t_frame ≤ t_sample < t_next.
  const auto times = frameTimes(p.out / "frame_times.csv");
  ASSERT_EQ(times.size(), static_cast<std::size_t>(kFrames));
  const AccelStream accel = AccelStream::read(p.out / "accel.csv");
  ASSERT_EQ(accel.extraColumns(), (std::vector<std::string>{"vertical", "time_ms"}));
  std::set<int> framesWithSample;
  for (int i = 0; i < kSamples; ++i) {
    const AccelSample& a = accel.samples()[static_cast<std::size_t>(i)];
    EXPECT_EQ(a.lateral, i) << "samples in the order sent";
    EXPECT_EQ(a.extras[0], 9.5);
    const double t = a.extras[1];
    EXPECT_LE(times.at(a.frame), t) << "sample " << i;
    if (times.count(a.frame + 1)) {
      EXPECT_LT(t, times.at(a.frame + 1)) << "sample " << i;
    }
    framesWithSample.insert(a.frame);
  }
  EXPECT_EQ(j["accel_frames_own_sample"], framesWithSample.size());
  // 60 samples over ~0.25 s at 30 fps touch about 8 frames: several samples per frame.
  EXPECT_GE(framesWithSample.size(), 3u);
  EXPECT_LT(framesWithSample.size(), static_cast<std::size_t>(kSamples));

  const Drive d = Drive::open(p.out);
  EXPECT_EQ(d.extra()["recording"]["state"], "complete");
  EXPECT_EQ(d.extra()["recording"]["stats"]["frames_captured"], kFrames);
}

TEST(DriveRecorder, KilledRecorderLeavesALoadableDrive) {
  TempDir tmp;
  Pty pty;
  const std::string camera = testCamera(tmp, 300);  // 10 s: the recorder is killed long before (the waits below are generous for loaded CI machines)
  const fs::path out = tmp / "drive";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const std::string cli = DIGIHEAD_CLI;
    const std::string accel = pty.slave();
    ::execl(cli.c_str(), cli.c_str(), "record", "--quiet", "--camera", camera.c_str(), "--accel", accel.c_str(), "--out",
            out.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const bool started = waitFor(out / "frames" / "000005.jpg", 20000ms);
  for (int i = 0; i < 30 && started; ++i) {
    pty.send(std::to_string(i * 0.5));
    std::this_thread::sleep_for(5ms);
  }
  std::this_thread::sleep_for(150ms);
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(started);
  ASSERT_TRUE(WIFSIGNALED(status));

  const Drive d = Drive::open(out);
  EXPECT_EQ(d.extra()["recording"]["state"], "recording") << "it never got to finish";
  const DriveSummary s = summariseDrive(d);
  EXPECT_GE(s.frames, 6u);
  EXPECT_EQ(s.firstFrame, 0);
  // Samples are written a frame behind; most of the 30 are in.
  const AccelStream accel = AccelStream::read(d.accelPath());
  EXPECT_GE(accel.samples().size(), 20u);
  EXPECT_LE(accel.samples().size(), 30u);
  for (std::size_t i = 0; i < accel.samples().size(); ++i) EXPECT_EQ(accel.samples()[i].lateral, static_cast<double>(i) * 0.5);
  const auto r = runCommand(std::string(DIGIHEAD_CLI) + " info " + out.string());
  EXPECT_EQ(r.exitCode, 0) << r.err;
}

TEST(DriveRecorder, RefusesToRecordIntoAFolderWithFiles) {
  TempDir tmp;
  digihead::test::writeText(tmp / "drive" / "x.txt", "x");
  RecordParams p;
  p.camera = testCamera(tmp, 3);
  p.out = tmp / "drive";
  DriveRecorder rec(p);
  EXPECT_THROW(rec.start(), OutputError);
  RecordParams q;
  q.camera = (tmp / "no-such-camera.avi").string();
  q.out = tmp / "other";
  DriveRecorder rec2(q);
  EXPECT_THROW(rec2.start(), InputError);
}

TEST(DriveRecorder, RecordsAVideoDrive) {
  TempDir tmp;
  RecordParams p;
  p.camera = testCamera(tmp, 15);
  p.out = tmp / "drive";
  p.video = true;
  DriveRecorder rec(p);
  rec.start();
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (rec.stats().running && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(10ms);
  rec.stop();
  EXPECT_EQ(rec.stats().framesCaptured, 15u);
  EXPECT_EQ(rec.stats().framesWritten, 15u) << "a video is written whole: a dropped frame is repeated";
  const Drive d = Drive::open(p.out);
  EXPECT_EQ(d.video(), "video.avi");
  const DriveSummary s = summariseDrive(d);
  EXPECT_EQ(s.frames, 15u);
  EXPECT_EQ(s.width, 320);
}

TEST(FrameFileName, FramesAndMasksOfOneFramePairUp) {
  EXPECT_EQ(AnnotationStore("/d/annotations").maskPath(17).filename().string(), "000017.png");
  EXPECT_EQ(FrameWriter::jpegName(17), "000017.jpg");
}
