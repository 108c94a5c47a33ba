#include "test_support.h"

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "drive/drive.h"

namespace fs = std::filesystem;

namespace digihead::test {

TempDir::TempDir() {
  std::random_device rd;
  for (;;) {
    m_path = fs::temp_directory_path() / ("digihead-test-" + std::to_string(rd()));
    if (fs::create_directory(m_path)) break;
  }
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::permissions(m_path, fs::perms::owner_all, fs::perm_options::add, ec);
  fs::remove_all(m_path, ec);
}

cv::Mat numberedFrame(int frame, cv::Size size, bool color) {
  cv::Mat m(size, color ? CV_8UC3 : CV_8UC1);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const int v = (frame * 7 + x * 3 + y * 5) & 255;
      if (color) m.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(v), static_cast<uchar>(frame & 255), static_cast<uchar>((x ^ y) & 255));
      else m.at<uchar>(y, x) = static_cast<uchar>(v);
    }
  return m;
}

void writeImageDrive(const fs::path& dir, int first, int count, cv::Size size, bool color, const std::string& ext) {
  fs::create_directories(dir / "frames");
  Drive d = Drive::create(dir, dir.filename().string(), 30);
  d.setFramesPattern("frames/%06d." + ext);
  d.save();
  for (int f = first; f < first + count; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "%06d.", f);
    cv::imwrite((dir / "frames" / (name + ext)).string(), numberedFrame(f, size, color));
  }
}

void writeText(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

std::map<std::string, std::string> filesUnder(const std::filesystem::path& dir) {
  std::map<std::string, std::string> files;
  if (!std::filesystem::exists(dir)) return files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files[std::filesystem::relative(e.path(), dir).string()] = readText(e.path());
  return files;
}

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

CommandResult runCommand(const std::string& commandLine) {
  TempDir tmp;
  const std::string cmd = commandLine + " >" + (tmp / "out").string() + " 2>" + (tmp / "err").string();
  const int status = std::system(cmd.c_str());
  CommandResult r;
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readText(tmp / "out");
  r.err = readText(tmp / "err");
  return r;
}

}  // namespace digihead::test
