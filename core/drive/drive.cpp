#include "drive/drive.h"

#include <fstream>
#include <sstream>
#include <utility>

#include "common/error.h"
#include "drive/atomic_file.h"
#include "drive/json_file.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace digihead {
namespace {

const char* typeName(const json& v) { return v.type_name(); }

}  // namespace

Drive Drive::open(const fs::path& dir) {
  const fs::path jsonFile = dir / "drive.json";
  const std::string file = jsonFile.string();
  std::ifstream in(jsonFile, std::ios::binary);
  if (!in) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw InputError(dir.string(), "", "not a drive folder (it does not exist)");
    throw InputError(file, "", "cannot open drive.json (is this a drive folder?)");
  }
  std::stringstream ss;
  ss << in.rdbuf();
  json j = parseJsonText(ss.str(), file);
  if (!j.is_object()) throw InputError(file, "", "top level must be a JSON object");

  auto requireKey = [&](const char* key) -> const json& {
    if (!j.contains(key)) throw InputError(file, std::string("key '") + key + "'", "missing");
    return j[key];
  };
  auto wrongType = [&](const char* key, const char* want) {
    throw InputError(file, std::string("key '") + key + "'", std::string("must be ") + want + ", found " + typeName(j[key]));
  };

  const json& format = requireKey("format");
  if (!format.is_string() || format.get<std::string>() != kFormatName)
    throw InputError(file, "key 'format'", std::string("must be \"") + kFormatName + "\"");
  const json& version = requireKey("version");
  if (!version.is_number_integer()) wrongType("version", "an integer");
  if (version.get<int>() != kFormatVersion)
    throw InputError(file, "key 'version'",
                     "version " + std::to_string(version.get<int>()) + " is not supported (this build reads version " +
                         std::to_string(kFormatVersion) + ")");

  Drive d;
  d.m_dir = dir;
  d.m_name = dir.filename().string();
  if (j.contains("name")) {
    if (!j["name"].is_string()) wrongType("name", "a string");
    d.m_name = j["name"].get<std::string>();
  }
  if (j.contains("fps")) {
    if (!j["fps"].is_number()) wrongType("fps", "a number");
    d.m_fps = j["fps"].get<double>();
    if (!(d.m_fps > 0 && d.m_fps <= 1000)) throw InputError(file, "key 'fps'", "must be in (0, 1000]");
  }
  if (j.contains("movement_lag")) {
    if (!j["movement_lag"].is_number_integer()) wrongType("movement_lag", "an integer");
    d.m_lag = j["movement_lag"].get<int>();
    if (d.m_lag < 1) throw InputError(file, "key 'movement_lag'", "must be at least 1");
  }
  const bool hasFrames = j.contains("frames"), hasVideo = j.contains("video");
  if (hasFrames == hasVideo) throw InputError(file, "keys 'frames'/'video'", "exactly one of them must be given");
  if (hasFrames) {
    if (!j["frames"].is_string()) wrongType("frames", "a string");
    d.m_framesPattern = j["frames"].get<std::string>();
    d.m_video.clear();
  } else {
    if (!j["video"].is_string()) wrongType("video", "a string");
    d.m_video = j["video"].get<std::string>();
    d.m_framesPattern.clear();
  }
  if (j.contains("first_frame")) {
    if (!j["first_frame"].is_number_integer()) wrongType("first_frame", "an integer");
    d.m_videoFirstFrame = j["first_frame"].get<int>();
  }
  // The camera's horizon and centre column, in pixels of the drive's frames
  // (checked against the frame size when the geometry is read: cameraGeometry()).
  for (const auto& [key, member] : {std::pair{"horizon_row", &d.m_horizonRow}, std::pair{"centre_column", &d.m_centreColumn}}) {
    if (!j.contains(key)) continue;
    if (!j[key].is_number()) wrongType(key, "a number");
    const double v = j[key].get<double>();
    if (!(v >= 0 && v <= 20000)) throw InputError(file, std::string("key '") + key + "'", "must be a pixel position, 0 or more");
    *member = v;
  }
  for (const char* k : {"format", "version", "name", "fps", "movement_lag", "frames", "video", "first_frame", "horizon_row",
                        "centre_column"})
    j.erase(k);
  d.m_extra = std::move(j);
  return d;
}

Drive Drive::create(const fs::path& dir, std::string name, double fps) {
  Drive d;
  d.m_dir = dir;
  d.m_name = std::move(name);
  d.m_fps = fps;
  return d;
}

void Drive::save() const {
  json j = m_extra;
  j["format"] = kFormatName;
  j["version"] = kFormatVersion;
  j["name"] = m_name;
  j["fps"] = m_fps;
  j["movement_lag"] = m_lag;
  if (!m_video.empty()) {
    j["video"] = m_video;
    if (m_videoFirstFrame != 0) j["first_frame"] = m_videoFirstFrame;
  } else {
    j["frames"] = m_framesPattern;
  }
  if (m_horizonRow) j["horizon_row"] = *m_horizonRow;
  if (m_centreColumn) j["centre_column"] = *m_centreColumn;
  std::error_code ec;
  fs::create_directories(m_dir, ec);
  writeFileAtomically(jsonPath(), j.dump(2) + "\n");
}

cv::Size Drive::frameSize() const { return openFrames()->frameSize(); }

std::unique_ptr<FrameSource> Drive::openFrames() const {
  if (!m_video.empty()) return std::make_unique<VideoSource>(m_dir / m_video, m_videoFirstFrame);
  return std::make_unique<ImageSequenceSource>(m_dir, m_framesPattern);
}

}  // namespace digihead
