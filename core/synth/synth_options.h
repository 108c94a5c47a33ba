#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/core/types.hpp>

namespace digihead {

/// What kind of world the synthetic drive goes through.
enum class SynthStyle {
  City,     ///< street grid: straight blocks, right-angle turns, stops, parked and oncoming cars
  Mountain,  ///< continuous bends, no stops, close trees and grass walls, sun glare
  Suburb     ///< the city's street grid made hard for region classifiers: cast shadows, exposure and white-balance
             ///< drift, patched and worn road surface, pedestrians and parked cars at the lane edge, a car ahead
};

/// Light and weather of a suburb drive (the other styles are always Day).
enum class SynthConditions {
  Day,   ///< sun 25°–42° high
  Dusk,  ///< sun 3°–7° high and warm, long shadows, high gain (more noise)
  Wet    ///< overcast (weak sun, soft shadows), dark wet asphalt with puddles mirroring the sky
};

/// Whether the style drives the street grid (Route::city, stops, parking strips).
inline bool isStreetGrid(SynthStyle s) { return s == SynthStyle::City || s == SynthStyle::Suburb; }

std::string toString(SynthStyle s);
/// "city", "mountain" or "suburb"; throws std::invalid_argument otherwise.
SynthStyle synthStyleFromString(const std::string& s);
std::string toString(SynthConditions c);
/// "day", "dusk" or "wet"; throws std::invalid_argument otherwise.
SynthConditions synthConditionsFromString(const std::string& s);

/// Everything that determines a synthetic drive. The same options give a
/// byte-identical drive (whatever the thread count).
///
/// Camera mount conventions (vehicle frame): `cameraLateral` > 0 puts the
/// camera right of the vehicle's centre line; `cameraYawDeg` > 0 turns it to
/// the left (counter-clockwise seen from above); `cameraPitchDeg` > 0 tilts it
/// up. `fovDeg` is the horizontal field of view of the pinhole camera.
struct SynthOptions {
  SynthStyle style = SynthStyle::City;
  SynthConditions conditions = SynthConditions::Day;  ///< suburb only
  int frames = 300;
  cv::Size size{640, 480};
  std::uint64_t seed = 1;                  ///< driving, traffic, camera noise, annotator
  std::optional<std::uint64_t> routeSeed;  ///< road geometry and scenery (default: seed)
  bool reverse = false;                    ///< drive the same route the other way
  double fps = 30;
  int movementLag = 10;
  double cameraYawDeg = 0;
  double cameraPitchDeg = -3;
  double cameraHeight = 1.2;   ///< metres above the road
  double cameraLateral = 0.35; ///< metres, positive = right of the vehicle centre (passenger seat)
  double fovDeg = 60;
  int jpegQuality = 90;
  std::string name;            ///< drive name; empty = "<style>-r<route seed>-s<seed>[-rev]"

  std::uint64_t effectiveRouteSeed() const { return routeSeed.value_or(seed); }
  std::string effectiveName() const;
  /// Throws std::invalid_argument naming the bad option.
  void validate() const;
  /// The options as written into drive.json ("generator" → "options").
  nlohmann::json toJson() const;
};

}  // namespace digihead
