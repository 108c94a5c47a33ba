#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "synth/synthetic_drive.h"
#include "test_support.h"

using namespace digihead;
using digihead::test::TempDir;

namespace {

// FNV-1a over every file of a drive (name and bytes, in name order).
std::uint64_t driveHash(const std::filesystem::path& dir) {
  std::uint64_t h = 1469598103934665603ULL;
  auto eat = [&h](const std::string& s) {
    for (const unsigned char c : s) { h ^= c; h *= 1099511628211ULL; }
  };
  for (const auto& [name, bytes] : digihead::test::filesUnder(dir)) {
    eat(name);
    eat(bytes);
  }
  return h;
}

std::string hex(std::uint64_t v) {
  char b[20];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

std::string hashOf(SynthStyle style, bool reverse) {
  SynthOptions o;
  o.style = style;
  o.frames = 12;
  o.size = cv::Size(160, 120);
  o.seed = 3;
  o.routeSeed = 7;
  o.reverse = reverse;
  o.name = "fixed";
  TempDir d;
  generateSyntheticDrive(o, d.path(), {}, SynthRun{2, true});
  return hex(driveHash(d.path()));
}

}  // namespace

// The existing styles render exactly what they rendered before the suburb
// style was added: every figure and committed drive made from them depends on
// it. The hashes were taken from the build before that change.
TEST(SynthStyleReproducible, CityAndMountainDrivesAreByteForByteUnchanged) {
  EXPECT_EQ(hashOf(SynthStyle::City, false), "b4341810755a78e3");
  EXPECT_EQ(hashOf(SynthStyle::City, true), "8c810dac2f6a9886");
  EXPECT_EQ(hashOf(SynthStyle::Mountain, false), "5938110f773c1946");
  EXPECT_EQ(hashOf(SynthStyle::Mountain, true), "5cd92018de98d6ae");
}
