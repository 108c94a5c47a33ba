// Output that cannot be written (missing or unwritable folder, a disk that
// fills up): every writer throws an OutputError naming the file, the previous
// file under that name stays whole, and no temporary is left behind.
#include <gtest/gtest.h>

#include <sys/mount.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include <opencv2/core.hpp>

#include "accel/accel_model.h"
#include "common/error.h"
#include "drive/accel_stream.h"
#include "drive/annotation_store.h"
#include "drive/atomic_file.h"
#include "drive/drive.h"
#include "movement/detection_file.h"
#include "pgrid/pgrid_set.h"
#include "test_support.h"

using namespace digihead;
using digihead::test::readText;
using digihead::test::TempDir;
namespace fs = std::filesystem;

namespace {

struct FaultAfter {
  explicit FaultAfter(long long bytes) { setAtomicWriteFaultAfterBytes(bytes); }
  ~FaultAfter() { setAtomicWriteFaultAfterBytes(-1); }
};

std::size_t entries(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

// One writer of the project: writes a version `v` of its file into `dir`.
struct Writer {
  std::string name;
  std::string file;  // relative to dir
  std::function<void(const fs::path& dir, int v)> write;
};

std::vector<Writer> writers() {
  std::vector<Writer> w;
  w.push_back({"drive.json", "drive.json", [](const fs::path& dir, int v) {
                 Drive d = Drive::create(dir, "drive " + std::to_string(v), 30);
                 d.extra()["note"] = std::string(static_cast<std::size_t>(50 * v), 'n');
                 d.save();
               }});
  w.push_back({"accel.csv", "accel.csv", [](const fs::path& dir, int v) {
                 AccelStream s;
                 for (int f = 0; f < 20 * v; ++f) s.append({f, 0.25 * f, {}});
                 s.write(dir / "accel.csv");
               }});
  w.push_back({"movement.csv", "annotations/movement.csv", [](const fs::path& dir, int v) {
                 MovementDots dots;
                 for (int f = 0; f < 10 * v; ++f) dots.set({f, 1.5 * f, 2.0, {}});
                 AnnotationStore(dir / "annotations").writeMovement(dots);
               }});
  w.push_back({"region mask", "annotations/regions/000007.png", [](const fs::path& dir, int v) {
                 cv::Mat m(24, 32, CV_8UC1);
                 cv::randu(m, 0, 3);
                 m.row(0).setTo(v % 3);
                 AnnotationStore(dir / "annotations").writeMask(7, m);
               }});
  w.push_back({"grid set", "g.pgrids", [](const fs::path& dir, int v) {
                 PGridSet set;
                 for (int i = 0; i < v; ++i) set.add(i % 3, cv::Mat(12, 16, CV_8UC1, cv::Scalar(1 + i % 2)));
                 set.save(dir / "g.pgrids");
               }});
  w.push_back({"detections", "detections.csv", [](const fs::path& dir, int v) {
                 std::vector<MovementEstimate> e(static_cast<std::size_t>(5 * v));
                 for (std::size_t i = 0; i < e.size(); ++i) {
                   e[i].frame = static_cast<int>(i);
                   e[i].shiftX = static_cast<double>(i);
                   e[i].shiftY = 0;
                 }
                 writeDetections(dir / "detections.csv", e, 640, MovementClassifier{});
               }});
  w.push_back({"accel model", "model.json", [](const fs::path& dir, int v) {
                 static const AccelModel trained = [] {
                   AccelTrainingOptions t;
                   t.learner = AccelLearner::LeastSquares;
                   return AccelModel::train({test::randomAccelSamples(30, 3)}, t);
                 }();
                 AccelModel m = trained;
                 m.setProvenance({{"version", v}, {"note", std::string(static_cast<std::size_t>(40 * v), 'p')}});
                 m.save(dir / "model.json");
               }});
  return w;
}

}  // namespace

TEST(OutputFailure, DiskFullAtAnyByteKeepsTheOldFileForEveryWriter) {
  int attempts = 0;
  for (const Writer& w : writers()) {
    TempDir tmp;
    w.write(tmp.path(), 1);
    const fs::path target = tmp / w.file;
    const std::string before = readText(target);
    ASSERT_FALSE(before.empty()) << w.name;
    // How long the new version is, to fail at points all through it.
    TempDir probe;
    w.write(probe.path(), 2);
    const std::size_t newSize = readText(probe / w.file).size();
    const std::size_t folderEntries = entries(target.parent_path());
    for (std::size_t at = 0; at < newSize; at += std::max<std::size_t>(1, newSize / 17), ++attempts) {
      const FaultAfter fault(static_cast<long long>(at));
      try {
        w.write(tmp.path(), 2);
        ADD_FAILURE() << w.name << ": no error with the disk full after " << at << " bytes";
      } catch (const OutputError& e) {
        EXPECT_EQ(e.file(), target.string()) << w.name;
        EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
      }
      EXPECT_EQ(readText(target), before) << w.name << " after a failure at byte " << at;
      EXPECT_EQ(entries(target.parent_path()), folderEntries) << w.name << ": a temporary was left behind";
    }
    w.write(tmp.path(), 2);  // and with space again it works
    EXPECT_NE(readText(target), before) << w.name;
  }
  EXPECT_GT(attempts, 80);
}

TEST(OutputFailure, UnwritableOrMissingFolderNamesTheFileForEveryWriter) {
  for (const Writer& w : writers()) {
    TempDir tmp;
    // A regular file where a folder should be fails even for root, unlike permission bits.
    std::ofstream(tmp / "plain") << "x";
    const fs::path dir = tmp / "plain";
    try {
      w.write(dir, 1);
      ADD_FAILURE() << w.name << ": no error";
    } catch (const OutputError& e) {
      // The file itself, or the folder that could not be created for it.
      EXPECT_EQ(e.file().substr(0, dir.string().size()), dir.string()) << w.name << ": " << e.what();
    }
    EXPECT_EQ(readText(dir), "x");
  }
}

// A real full disk and a read-only file system, where the machine lets a test
// mount a small tmpfs (root in a container usually may; CI runners may not).
TEST(OutputFailure, RealFullTmpfsAndReadOnlyMount) {
  TempDir tmp;
  const fs::path mnt = tmp / "mnt";
  fs::create_directories(mnt);
  if (::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=64k") != 0) GTEST_SKIP() << "cannot mount a tmpfs here";
  struct Unmount {
    fs::path p;
    ~Unmount() { ::umount2(p.c_str(), MNT_DETACH); }
  } unmount{mnt};
  writeFileAtomically(mnt / "drive.json", std::string(1000, 'a'));
  {  // Fill the rest of the file system.
    std::ofstream filler(mnt / "filler", std::ios::binary);
    const std::string block(4096, 'f');
    for (int i = 0; i < 64 && filler; ++i) filler << block;
  }
  try {
    writeFileAtomically(mnt / "drive.json", std::string(20000, 'b'));
    FAIL() << "the tmpfs did not fill up";
  } catch (const OutputError& e) {
    EXPECT_EQ(e.file(), (mnt / "drive.json").string());
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
  }
  EXPECT_EQ(readText(mnt / "drive.json"), std::string(1000, 'a'));
  EXPECT_EQ(entries(mnt), 2u);
  fs::remove(mnt / "filler");
  ASSERT_EQ(::mount("tmpfs", mnt.c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, "size=64k"), 0);
  try {
    writeFileAtomically(mnt / "drive.json", std::string(10, 'c'));
    FAIL();
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("Read-only file system"), std::string::npos) << e.what();
  }
  EXPECT_EQ(readText(mnt / "drive.json"), std::string(1000, 'a'));
}
