#include <gtest/gtest.h>

#include "common/error.h"
#include "drive/drive.h"
#include "test_support.h"

using namespace digihead;
using digihead::test::TempDir;
using digihead::test::writeText;

namespace {
std::string errorOf(const std::filesystem::path& dir) {
  return test::errorOf([&] { Drive::open(dir); }, "");
}
}  // namespace

TEST(Drive, RoundTripKeepsUnknownKeys) {
  TempDir tmp;
  writeText(tmp / "drive.json",
            R"({"format":"digihead-drive","version":1,"name":"trip","fps":25,"frames":"img/f%05d.png",)"
            R"("movement_lag":5,"camera":{"fov_deg":60},"notes":"keep me"})");
  Drive d = Drive::open(tmp.path());
  EXPECT_EQ(d.name(), "trip");
  EXPECT_DOUBLE_EQ(d.fps(), 25);
  EXPECT_EQ(d.movementLag(), 5);
  EXPECT_EQ(d.framesPattern(), "img/f%05d.png");
  EXPECT_EQ(d.extra()["camera"]["fov_deg"], 60);
  d.setName("renamed");
  d.save();
  const Drive again = Drive::open(tmp.path());
  EXPECT_EQ(again.name(), "renamed");
  EXPECT_EQ(again.movementLag(), 5);
  EXPECT_EQ(again.extra()["notes"], "keep me");
  EXPECT_EQ(again.extra()["camera"]["fov_deg"], 60);
}

TEST(Drive, DefaultsLagTenAndVideoKey) {
  TempDir tmp;
  writeText(tmp / "drive.json", R"({"format":"digihead-drive","version":1,"video":"drive.mkv"})");
  const Drive d = Drive::open(tmp.path());
  EXPECT_EQ(d.movementLag(), 10);
  EXPECT_EQ(d.video(), "drive.mkv");
  EXPECT_TRUE(d.framesPattern().empty());
}

TEST(Drive, MalformedJsonNamesFileAndLine) {
  TempDir tmp;
  writeText(tmp / "drive.json", "{\n\"format\": \"digihead-drive\",\n\"version\": 1,,\n}");
  const std::string e = errorOf(tmp.path());
  EXPECT_NE(e.find((tmp / "drive.json").string() + ": line 3: not valid JSON"), std::string::npos) << e;
}

TEST(Drive, WrongVersionMissingAndWrongTypedKeys) {
  TempDir tmp;
  writeText(tmp / "drive.json", R"({"format":"digihead-drive","version":2,"frames":"frames/%06d.jpg"})");
  EXPECT_NE(errorOf(tmp.path()).find("key 'version': version 2 is not supported"), std::string::npos);
  writeText(tmp / "drive.json", R"({"format":"digihead-drive","frames":"frames/%06d.jpg"})");
  EXPECT_NE(errorOf(tmp.path()).find("key 'version': missing"), std::string::npos);
  writeText(tmp / "drive.json", R"({"format":"digihead-drive","version":1,"fps":"thirty","frames":"frames/%06d.jpg"})");
  EXPECT_NE(errorOf(tmp.path()).find("key 'fps': must be a number, found string"), std::string::npos);
  writeText(tmp / "drive.json", R"({"format":"digihead-drive","version":1})");
  EXPECT_NE(errorOf(tmp.path()).find("exactly one of them"), std::string::npos);
  writeText(tmp / "drive.json", R"({"format":"other","version":1,"frames":"x%d.png"})");
  EXPECT_NE(errorOf(tmp.path()).find("key 'format'"), std::string::npos);
  writeText(tmp / "drive.json", R"([1,2])");
  EXPECT_NE(errorOf(tmp.path()).find("top level must be a JSON object"), std::string::npos);
  EXPECT_NE(errorOf(tmp / "nope").find("does not exist"), std::string::npos);
}
