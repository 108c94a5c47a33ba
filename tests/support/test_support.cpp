#include "test_support.h"

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "accel/accel_samples.h"
#include "drive/annotation_store.h"
#include "drive/drive.h"
#include "drive/frame_file_name.h"
#include "movement/movement_estimate.h"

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

namespace {

// The dot columns of a movement CSV moved with the pixels; rows of frames outside [first, end) dropped.
void copyMovementCsv(const fs::path& src, const fs::path& dst, double sx, double sy, int cropTop, int first, int end) {
  std::ifstream in(src);
  if (!in) return;
  std::string header, line;
  std::getline(in, header);
  std::vector<std::string> names;
  {
    std::istringstream h(header);
    std::string c;
    while (std::getline(h, c, ',')) names.push_back(c);
  }
  std::ostringstream out;
  out << header << "\n";
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::istringstream l(line);
    std::string c;
    while (std::getline(l, c, ',')) cells.push_back(c);
    const int frame = std::stoi(cells.at(0));
    if (frame < first || (end >= 0 && frame >= end)) continue;
    for (std::size_t i = 0; i < cells.size() && i < names.size(); ++i) {
      if (names[i] == "dot_x") cells[i] = std::to_string((std::stod(cells[i]) + 0.5) * sx - 0.5);
      if (names[i] == "dot_y") cells[i] = std::to_string((std::stod(cells[i]) + 0.5) * sy - 0.5 - cropTop);
    }
    for (std::size_t i = 0; i < cells.size(); ++i) out << (i ? "," : "") << cells[i];
    out << "\n";
  }
  writeText(dst, out.str());
}

}  // namespace

cv::Size writeSecondCameraCopy(const fs::path& src, const fs::path& dst, double scale, int cropTop, int first, int end) {
  const Drive from = Drive::open(src);
  const bool plain = scale == 1 && cropTop == 0;
  const cv::Size size = from.frameSize();
  const cv::Size scaled(static_cast<int>(std::lround(size.width * scale)), static_cast<int>(std::lround(size.height * scale)));
  const cv::Rect keep(0, cropTop, scaled.width, scaled.height - cropTop);
  const double sx = static_cast<double>(scaled.width) / size.width, sy = static_cast<double>(scaled.height) / size.height;
  const auto inRange = [&](int f) { return f >= first && (end < 0 || f < end); };
  fs::create_directories(dst);
  const auto convert = [&](const cv::Mat& image, int interpolation) {
    cv::Mat out;
    cv::resize(image, out, scaled, 0, 0, interpolation);
    return cv::Mat(out(keep)).clone();
  };
  const std::unique_ptr<FrameSource> frames = from.openFrames();
  for (int f : frames->presentFrames()) {
    if (!inRange(f)) continue;
    char name[512];
    std::snprintf(name, sizeof name, from.framesPattern().c_str(), f);
    const fs::path target = dst / name;
    fs::create_directories(target.parent_path());
    if (plain) fs::copy_file(src / name, target, fs::copy_options::overwrite_existing);
    else cv::imwrite(target.string(), convert(frames->read(f, FrameMode::Color), cv::INTER_LINEAR), {cv::IMWRITE_JPEG_QUALITY, 95});
  }
  for (const char* masks : {"annotations/regions", "truth/regions"}) {
    std::error_code ec;
    if (!fs::is_directory(src / masks, ec)) continue;
    fs::create_directories(dst / masks);
    for (const auto& e : fs::directory_iterator(src / masks)) {
      const std::string stem = e.path().stem().string();
      if (e.path().extension() != ".png" || stem.empty() || stem.find_first_not_of("0123456789") != std::string::npos ||
          !inRange(std::stoi(stem)))
        continue;
      const fs::path target = dst / masks / e.path().filename();
      if (plain) fs::copy_file(e.path(), target, fs::copy_options::overwrite_existing);
      else cv::imwrite(target.string(), convert(cv::imread(e.path().string(), cv::IMREAD_UNCHANGED), cv::INTER_NEAREST));
    }
  }
  for (const char* csv : {"annotations/movement.csv", "truth/movement.csv"})
    copyMovementCsv(src / csv, dst / csv, plain ? 1 : sx, plain ? 1 : sy, cropTop, first, end);
  std::error_code ec;
  if (fs::exists(src / "accel.csv", ec)) fs::copy_file(src / "accel.csv", dst / "accel.csv", fs::copy_options::overwrite_existing);
  nlohmann::json j = nlohmann::json::parse(readText(src / "drive.json"));
  j.erase("intrinsics");
  if (!plain) {
    j.erase("horizon_row");
    j.erase("centre_column");
  }
  writeText(dst / "drive.json", j.dump(2) + "\n");
  return plain ? size : keep.size();
}

void writeTexturedDrive(const fs::path& dir, int count, cv::Size size, int lag, std::uint64_t seed, int worldWidth) {
  fs::create_directories(dir / "frames");
  Drive d = Drive::create(dir, "textured", 30);
  d.setMovementLag(lag);
  d.save();
  cv::RNG rng(seed);
  cv::Mat world(size.height, worldWidth, CV_8UC3);
  rng.fill(world, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(world, world, cv::Size(5, 5), 1.5);
  for (int f = 0; f < count; ++f)
    cv::imwrite((dir / "frames" / frameFileName(f, "jpg")).string(), world(cv::Rect(2 * f, 0, size.width, size.height)).clone());
}

void truncateFile(const fs::path& path, double fraction) {
  const std::string all = readText(path);
  writeText(path, all.substr(0, static_cast<std::size_t>(static_cast<double>(all.size()) * fraction)));
}

MovementDots writeTwoFrameDrive(const fs::path& dir, bool rightUnsafe) {
  writeImageDrive(dir, 0, 10, {8, 4});
  cv::Mat a(4, 8, CV_8UC1, cv::Scalar(2));
  a(cv::Rect(0, 2, 8, 2)).setTo(1);
  cv::Mat b = a.clone();
  if (rightUnsafe) b(cv::Rect(4, 2, 4, 2)).setTo(2);
  return writeHandFrames(dir, {{3, a, {3.5, 1.5}}, {6, b, {3.5, 1.5}}});
}

MovementDots writeHandFrames(const fs::path& drive, const std::vector<HandFrame>& frames) {
  const AnnotationStore store(drive / "annotations");
  MovementDots dots;
  for (const HandFrame& f : frames) {
    store.writeMask(f.frame, f.mask);
    dots.set({f.frame, f.dot.x, f.dot.y, {}});
  }
  store.writeMovement(dots);
  return dots;
}

MovementEstimate shiftEstimate(int frame, double shiftX) {
  MovementEstimate e;
  e.frame = frame;
  e.shiftX = shiftX;
  e.shiftY = 0;
  return e;
}

AccelSampleSet randomAccelSamples(int rows, unsigned seed, double weight40) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, 1);
  AccelSampleSet s;
  s.frameWidth = 640;
  s.features.resize(rows, 74);
  s.shiftPx.resize(rows);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < 74; ++c) s.features(r, c) = n(rng);
    s.shiftPx(r) = 10 * s.features(r, 3);
    if (weight40 != 0) s.shiftPx(r) += weight40 * s.features(r, 40);
    s.frames.push_back(r);
  }
  return s;
}

}  // namespace digihead::test
