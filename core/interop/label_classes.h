#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core/matx.hpp>

#include "drive/annotation_store.h"

namespace digihead {

/// A class of a colour-coded label format: its name and RGB colour.
struct ColourClass {
  std::string name;
  cv::Vec3b rgb;  ///< R, G, B (not OpenCV's BGR)
};

/// CamVid's 32 classes and their colours (label_colors.txt of the CamVid
/// release, Brostow et al. 2008), in that file's order.
const std::vector<ColourClass>& camvidClasses();

/// A Cityscapes label id and its name (cityscapesScripts' labels.py, ids 0 to 33).
struct CityscapesClass {
  int id;
  const char* name;
};
const std::vector<CityscapesClass>& cityscapesClasses();

/// The ids DigiHead's Cityscapes export writes: safe as `road`, unsafe as
/// `static` (any other object), unannotated as `unlabeled`.
constexpr int kCityscapesUnlabeled = 0;
constexpr int kCityscapesUnsafe = 4;
constexpr int kCityscapesSafe = 7;

/// The Pascal VOC colour map (VOCdevkit's VOClabelcolormap): entry i's RGB
/// from the bits of i; 0 black, 1 (128, 0, 0), 2 (0, 128, 0), 255 (224, 224, 192).
std::vector<cv::Vec3b> vocPalette();
/// The indices DigiHead's VOC export writes: 1 safe, 2 unsafe, 255 void (unannotated).
constexpr unsigned char kVocSafe = 1;
constexpr unsigned char kVocUnsafe = 2;
constexpr unsigned char kVocVoid = 255;

/// The classes of DigiHead's CVAT export, in labelmap.txt order.
const std::vector<ColourClass>& digiheadCvatClasses();

/// CVAT's `labelmap.txt` ("Segmentation mask 1.1"): a comment line
/// `# label:color_rgb:parts:actions`, then one `name:R,G,B:parts:actions` a class.
std::string cvatLabelmapText(const std::vector<ColourClass>& classes);
/// @throws InputError naming the file and line (a line without three fields,
///         a colour that is not three integers 0–255, a name or colour given twice)
std::vector<ColourClass> readCvatLabelmap(const std::filesystem::path& path);

/// The road-scene default for a class name: void, unlabelled, background and
/// the like → unannotated; road, lane and road markings → safe; anything else
/// → unsafe. Names are compared case-insensitively, ignoring anything but
/// letters and digits ("Lane_Mkgs Driv" = "lanemkgsdriv").
RegionLabel roadSceneDefault(std::string_view className);

/// A mapping file (docs/formats.md, "Label mapping files"): one rule a line,
/// `KEY = safe | unsafe | unannotated`, where KEY is a class name, a numeric
/// id, or `*` (every class no other rule names); `#` starts a comment.
class LabelMapping {
 public:
  /// @throws InputError naming the file and line
  static LabelMapping read(const std::filesystem::path& path);
  static LabelMapping parse(const std::string& text, const std::string& name);

  /// The rule for a class, looked up by name (normalised as roadSceneDefault
  /// does) and then by id; then `*`. Empty if no rule applies.
  std::optional<RegionLabel> lookup(std::string_view name, std::optional<int> id = std::nullopt) const;
  bool empty() const { return m_rules.empty() && !m_fallback; }

 private:
  std::map<std::string, RegionLabel> m_rules;
  std::optional<RegionLabel> m_fallback;
};

/// A class name's key for comparisons: lower case, letters and digits only.
std::string normalisedClassName(std::string_view name);

}  // namespace digihead
