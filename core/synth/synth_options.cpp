#include "synth/synth_options.h"

#include <stdexcept>

#include "common/enum_names.h"

namespace digihead {

constexpr EnumName<SynthStyle> kStyleNames[] = {
    {SynthStyle::City, "city"}, {SynthStyle::Mountain, "mountain"}, {SynthStyle::Suburb, "suburb"}};
constexpr EnumName<SynthConditions> kConditionsNames[] = {
    {SynthConditions::Day, "day"}, {SynthConditions::Dusk, "dusk"}, {SynthConditions::Wet, "wet"}};

std::string toString(SynthStyle s) { return enumName(kStyleNames, s, "city"); }

SynthStyle synthStyleFromString(const std::string& s) {
  return enumFromName(kStyleNames, s, "style", "expected city, mountain or suburb");
}

std::string toString(SynthConditions c) { return enumName(kConditionsNames, c, "day"); }

SynthConditions synthConditionsFromString(const std::string& s) {
  return enumFromName(kConditionsNames, s, "conditions", "expected day, dusk or wet");
}

std::string SynthOptions::effectiveName() const {
  if (!name.empty()) return name;
  const std::string light = style == SynthStyle::Suburb && conditions != SynthConditions::Day ? "-" + toString(conditions) : "";
  return toString(style) + light + "-r" + std::to_string(effectiveRouteSeed()) + "-s" + std::to_string(seed) +
         (reverse ? "-rev" : "");
}

void SynthOptions::validate() const {
  auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
  if (frames < 1 || frames > 1000000) bad("--frames must be in [1, 1000000]");
  if (size.width < 16 || size.height < 16 || size.width > 8192 || size.height > 8192)
    bad("--size must be between 16x16 and 8192x8192");
  if (!(fps > 0 && fps <= 240)) bad("fps must be in (0, 240]");
  if (movementLag < 1) bad("movement lag must be ≥ 1");
  if (!(fovDeg >= 10 && fovDeg <= 150)) bad("--fov must be in [10, 150] degrees");
  if (!(cameraHeight >= 0.3 && cameraHeight <= 5)) bad("--camera-height must be in [0.3, 5] m");
  if (!(cameraLateral >= -1.5 && cameraLateral <= 1.5)) bad("--camera-lateral must be in [-1.5, 1.5] m");
  if (!(cameraYawDeg >= -30 && cameraYawDeg <= 30)) bad("--camera-yaw must be in [-30, 30] degrees");
  if (!(cameraPitchDeg >= -30 && cameraPitchDeg <= 30)) bad("--camera-pitch must be in [-30, 30] degrees");
  if (jpegQuality < 1 || jpegQuality > 100) bad("--jpeg-quality must be in [1, 100]");
  if (conditions != SynthConditions::Day && style != SynthStyle::Suburb) bad("--conditions dusk|wet needs --style suburb");
}

nlohmann::json SynthOptions::toJson() const {
  nlohmann::json j;
  j["style"] = toString(style);
  // Only the suburb has conditions; the other styles' drive.json stays as it was.
  if (style == SynthStyle::Suburb) j["conditions"] = toString(conditions);
  j["frames"] = frames;
  j["width"] = size.width;
  j["height"] = size.height;
  j["seed"] = seed;
  j["route_seed"] = effectiveRouteSeed();
  j["reverse"] = reverse;
  j["fps"] = fps;
  j["movement_lag"] = movementLag;
  j["camera_yaw_deg"] = cameraYawDeg;
  j["camera_pitch_deg"] = cameraPitchDeg;
  j["camera_height_m"] = cameraHeight;
  j["camera_lateral_m"] = cameraLateral;
  j["fov_deg"] = fovDeg;
  j["jpeg_quality"] = jpegQuality;
  return j;
}

}  // namespace digihead
