// The real digihead-cli on bad frames, cancellation, a killed batch job and
// absurd option values: a clear message, a non-zero exit where the job cannot
// go on, and never a partial file under an output's final name.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "drive/drive.h"
#include "drive/frame_file_name.h"
#include "pgrid/pgrid_set.h"
#include "test_support.h"

extern char** environ;

using namespace digihead;
using digihead::test::readText;
using digihead::test::runCommand;
using digihead::test::TempDir;
using digihead::test::writeText;
namespace fs = std::filesystem;

namespace {

std::string cli() { return DIGIHEAD_CLI; }

std::string frameName(int f) { return "frames/" + frameFileName(f, "jpg"); }

// A textured JPEG drive (the detectors find points in it).
void writeTexturedDrive(const fs::path& dir, int count, cv::Size size, int lag) {
  test::writeTexturedDrive(dir, count, size, lag, 11, size.width + 2 * count);
}

// Starts the CLI with stdout/stderr to files; returns its pid.
pid_t spawnCli(const std::vector<std::string>& args, const fs::path& out, const fs::path& err) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> all = {cli()};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

// Waits until process `pid` catches SIGINT (its InterruptGuard is installed),
// so the test's Ctrl-C reaches the command rather than killing it in start-up.
bool waitForSigintHandler(pid_t pid) {
  for (int i = 0; i < 1000; ++i) {
    std::ifstream status("/proc/" + std::to_string(pid) + "/status");
    std::string line;
    while (std::getline(status, line))
      if (line.rfind("SigCgt:", 0) == 0 && (std::stoull(line.substr(7), nullptr, 16) >> (SIGINT - 1) & 1)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

std::vector<std::string> leftovers(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST(CliReliability, DetectSkipsACorruptMiddleFrameAndStrictMakesItFatal) {
  TempDir tmp;
  writeTexturedDrive(tmp / "d", 20, cv::Size(96, 64), 3);
  test::truncateFile(tmp / "d" / frameName(8), 0.5);
  const std::string bad = (tmp / "d" / frameName(8)).string();

  auto r = runCommand(cli() + " detect --json --workers 2 " + (tmp / "d").string());
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.err, "warning: skipped 1 unreadable frame: " + bad +
                       " (frame 8): truncated JPEG (no end-of-image marker after the image data)\n");
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["skipped_frames"].size(), 1u);
  EXPECT_EQ(j["skipped_frames"][0]["frame"], 8);
  EXPECT_EQ(j["skipped_frames"][0]["file"], bad);
  ASSERT_EQ(j["frames"].size(), 20u);
  int valid = 0;
  for (const auto& f : j["frames"]) {
    const int t = f["frame"];
    if (t == 8 || t == 11) {
      EXPECT_TRUE(f["shift_x"].is_null()) << t;  // the bad frame and the one pairing with it
    }
    valid += !f["shift_x"].is_null();
  }
  EXPECT_EQ(valid, 20 - 3 - 2) << "every other frame with a partner still has an estimate";

  // --strict: fatal, naming the file and frame; an earlier output is left as it was.
  writeText(tmp / "out.csv", "old output\n");
  r = runCommand(cli() + " detect --strict --out " + (tmp / "out.csv").string() + " " + (tmp / "d").string());
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_EQ(r.err, "error: " + bad + ": frame 8: truncated JPEG (no end-of-image marker after the image data)\n");
  EXPECT_EQ(readText(tmp / "out.csv"), "old output\n");
  EXPECT_EQ(leftovers(tmp.path()), (std::vector<std::string>{"d", "out.csv"}));
  // Without --strict the same command writes the output.
  r = runCommand(cli() + " detect --out " + (tmp / "out.csv").string() + " " + (tmp / "d").string());
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(readText(tmp / "out.csv"), "old output\n");
}

TEST(CliReliability, CancelledDetectLeavesNoFileUnderTheFinalName) {
  TempDir tmp;
  writeTexturedDrive(tmp / "d", 600, cv::Size(160, 120), 10);
  const fs::path out = tmp / "o" / "detections.csv";
  fs::create_directories(out.parent_path());
  // SIGINT part-way: the job stops, exits 130 and writes nothing.
  const pid_t pid = spawnCli({"detect", "--method", "thesis", "--workers", "1", "--out", out.string(), (tmp / "d").string()},
                             tmp / "stdout", tmp / "stderr");
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(waitForSigintHandler(pid));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // into the frames
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "not a clean exit";
  if (WEXITSTATUS(status) == 0) GTEST_SKIP() << "the job finished before the interrupt (machine too fast)";
  EXPECT_EQ(WEXITSTATUS(status), 130) << readText(tmp / "stderr");
  EXPECT_EQ(readText(tmp / "stderr"), "cancelled\n");
  EXPECT_TRUE(leftovers(out.parent_path()).empty());
}

TEST(CliReliability, KilledDetectNeverLeavesAPartialOutput) {
  TempDir tmp;
  writeTexturedDrive(tmp / "d", 40, cv::Size(64, 48), 2);
  const fs::path out = tmp / "o" / "detections.csv";
  fs::create_directories(out.parent_path());
  auto r = runCommand(cli() + " detect --workers 1 --out " + out.string() + " " + (tmp / "d").string());
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::string complete = readText(out);
  const std::string old = "frame,old\n1,2\n";
  std::mt19937 rng(5);
  // Random kill points from process start to a little past a normal run's end.
  const auto t0 = std::chrono::steady_clock::now();
  r = runCommand(cli() + " detect --workers 1 --out " + out.string() + " " + (tmp / "d").string());
  const long long runUs = std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - t0).count();
  std::uniform_int_distribution<long long> delay(0, runUs * 5 / 4);
  int trials = 0, lost = 0, oldKept = 0, newWritten = 0;
  for (; trials < 8; ++trials) {
    writeText(out, old);
    const pid_t pid = spawnCli({"detect", "--workers", "1", "--out", out.string(), (tmp / "d").string()}, tmp / "stdout",
                               tmp / "stderr");
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(std::chrono::microseconds(delay(rng)));
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    const std::string now = readText(out);
    if (now == old) ++oldKept;
    else if (now == complete) ++newWritten;
    else ++lost;
    // A killed writer may leave its temporary (a dot-file), never anything under the final name.
    for (const auto& name : leftovers(out.parent_path()))
      EXPECT_TRUE(name == "detections.csv" || name.rfind(".detections.csv.tmp-", 0) == 0) << name;
  }
  EXPECT_EQ(lost, 0) << "of " << trials << " kills (" << oldKept << " old, " << newWritten << " new)";
  RecordProperty("kills", trials);
  RecordProperty("lost", lost);
}

TEST(CliReliability, AbsurdOptionValuesAreClearErrors) {
  TempDir tmp;
  writeTexturedDrive(tmp / "d", 12, cv::Size(48, 32), 2);
  const std::string d = (tmp / "d").string();
  struct Case {
    std::string args;
    std::string err;  // the start of stderr
  };
  PGridSet set;
  set.add(0, cv::Mat(32, 48, CV_8UC1, cv::Scalar(1)));
  set.save(tmp / "g.pgrids");
  const std::string g = (tmp / "g.pgrids").string();
  const std::vector<Case> cases = {
      {"detect --lag 1000 " + d, "error: --lag 1000 is longer than the drive (frames 0 to 11): no frame would have a partner"},
      {"detect --lag -3 " + d, "error: --lag must be at least 1 (0 = the drive's movement_lag)"},
      {"detect --workers -2 " + d, "error: --workers must be at least 1 (0 = all cores)"},
      {"detect --range 5:x " + d, "error: --range '5:x': 'x' is not a frame number"},
      {"compare-grids " + g + " " + g + " --threshold 1.5 --out " + (tmp / "c.png").string(),
       "error: --threshold must be in [0.5, 1)"},
      {"compare-grids " + g + " " + g + " --cell 0 --out " + (tmp / "c.png").string(), "error: --cell must be 1 to 255"},
      {"build-grids " + d + " --cell 0 --out " + (tmp / "b.pgrids").string(), "error: --cell must be 1 to 255"},
      {"build-grids " + d + " --subsample 7 --out " + (tmp / "b.pgrids").string(), "error: --subsample must be in (0, 1]"},
      {"annotate " + d + " --pgrids " + g + " --threshold 1.5 --out " + (tmp / "a").string(), "error: "},
      {"annotate " + d + " --pgrids " + g + " --cell 0 --out " + (tmp / "a").string(), "error: "},
  };
  for (const Case& c : cases) {
    const auto r = runCommand(cli() + " " + c.args);
    EXPECT_EQ(r.exitCode, 1) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.substr(0, c.err.size()), c.err) << c.args;
  }
}

// Grids of another camera (here 40×30, no geometry sidecar: horizon at their
// centre) are mapped onto the drive's frames (docs/appearance.md, "Across cameras").
TEST(CliReliability, GridOfAnotherImageSizeIsAlignedByAnnotate) {
  TempDir tmp;
  writeTexturedDrive(tmp / "d", 12, cv::Size(48, 32), 2);
  PGridSet set;
  set.add(0, cv::Mat(30, 40, CV_8UC1, cv::Scalar(1)));
  set.save(tmp / "g.pgrids");
  const auto r = runCommand(cli() + " annotate " + (tmp / "d").string() + " --pgrids " + (tmp / "g.pgrids").string() +
                            " --quiet --json --out " + (tmp / "a").string());
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  EXPECT_EQ(summary.at("camera_geometry").at("aligned"), true);
  EXPECT_EQ(summary.at("camera_geometry").at("reference").at("width"), 40);
  const cv::Mat mask = cv::imread((tmp / "a" / "regions" / "000000.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(mask.size(), cv::Size(48, 32));
  EXPECT_GT(cv::countNonZero(mask == 1), 0);
  EXPECT_EQ(cv::countNonZero(mask == 2), 0);  // the grids' only class is safe; uncovered pixels are unsure
}
