#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "common/error.h"
#include "drive/drive.h"
#include "interop/image_folder_import.h"
#include "test_support.h"

namespace digihead {
namespace {

namespace fs = std::filesystem;

TEST(ImageFolderImport, NaturalOrderAndNames) {
  test::TempDir tmp;
  fs::create_directories(tmp / "images");
  const char* names[] = {"img10.png", "img2.png", "img1.png"};
  for (int k = 0; k < 3; ++k) cv::imwrite((tmp / "images" / names[k]).string(), test::numberedFrame(k, {16, 8}));
  ImageFolderImportParams p;
  p.images = tmp / "images";
  p.out = tmp / "drive";
  const ImageFolderImportResult r = importImageFolder(p);
  EXPECT_EQ(r.frames, 3u);
  EXPECT_EQ(test::readText(tmp / "drive" / "frame_names.csv"), "source,frame\nimg1.png,0\nimg2.png,1\nimg10.png,2\n");
  const Drive d = Drive::open(tmp / "drive");
  EXPECT_EQ(d.framesPattern(), "frames/%06d.png");
  EXPECT_EQ(test::readText(tmp / "drive" / "frames" / "000002.png"), test::readText(tmp / "images" / "img10.png"));
  EXPECT_EQ(d.openFrames()->presentFrames(), (std::vector<int>{0, 1, 2}));
}

TEST(ImageFolderImport, MixedExtensionsAreRefused) {
  test::TempDir tmp;
  fs::create_directories(tmp / "images");
  cv::imwrite((tmp / "images" / "a.png").string(), test::numberedFrame(0, {16, 8}));
  cv::imwrite((tmp / "images" / "b.jpg").string(), test::numberedFrame(1, {16, 8}));
  ImageFolderImportParams p;
  p.images = tmp / "images";
  p.out = tmp / "drive";
  EXPECT_THROW(importImageFolder(p), InputError);
  EXPECT_FALSE(fs::exists(tmp / "drive"));
}

}  // namespace
}  // namespace digihead
