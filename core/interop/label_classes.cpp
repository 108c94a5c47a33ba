#include "interop/label_classes.h"

#include <cctype>
#include <fstream>
#include <set>
#include <sstream>

#include "common/error.h"

namespace digihead {

const std::vector<ColourClass>& camvidClasses() {
  static const std::vector<ColourClass> classes = {
      {"Animal", {64, 128, 64}},         {"Archway", {192, 0, 128}},         {"Bicyclist", {0, 128, 192}},
      {"Bridge", {0, 128, 64}},          {"Building", {128, 0, 0}},          {"Car", {64, 0, 128}},
      {"CartLuggagePram", {64, 0, 192}}, {"Child", {192, 128, 64}},          {"Column_Pole", {192, 192, 128}},
      {"Fence", {64, 64, 128}},          {"LaneMkgsDriv", {128, 0, 192}},    {"LaneMkgsNonDriv", {192, 0, 64}},
      {"Misc_Text", {128, 128, 64}},     {"MotorcycleScooter", {192, 0, 192}}, {"OtherMoving", {128, 64, 64}},
      {"ParkingBlock", {64, 192, 128}},  {"Pedestrian", {64, 64, 0}},        {"Road", {128, 64, 128}},
      {"RoadShoulder", {128, 128, 192}}, {"Sidewalk", {0, 0, 192}},          {"SignSymbol", {192, 128, 128}},
      {"Sky", {128, 128, 128}},          {"SUVPickupTruck", {64, 128, 192}}, {"TrafficCone", {0, 0, 64}},
      {"TrafficLight", {0, 64, 64}},     {"Train", {192, 64, 128}},          {"Tree", {128, 128, 0}},
      {"Truck_Bus", {192, 128, 192}},    {"Tunnel", {64, 0, 64}},            {"VegetationMisc", {192, 192, 0}},
      {"Void", {0, 0, 0}},               {"Wall", {64, 192, 0}},
  };
  return classes;
}

const std::vector<CityscapesClass>& cityscapesClasses() {
  static const std::vector<CityscapesClass> classes = {
      {0, "unlabeled"},     {1, "ego vehicle"}, {2, "rectification border"}, {3, "out of roi"}, {4, "static"},
      {5, "dynamic"},       {6, "ground"},      {7, "road"},                 {8, "sidewalk"},   {9, "parking"},
      {10, "rail track"},   {11, "building"},   {12, "wall"},                {13, "fence"},     {14, "guard rail"},
      {15, "bridge"},       {16, "tunnel"},     {17, "pole"},                {18, "polegroup"}, {19, "traffic light"},
      {20, "traffic sign"}, {21, "vegetation"}, {22, "terrain"},             {23, "sky"},       {24, "person"},
      {25, "rider"},        {26, "car"},        {27, "truck"},               {28, "bus"},       {29, "caravan"},
      {30, "trailer"},      {31, "train"},      {32, "motorcycle"},          {33, "bicycle"},
  };
  return classes;
}

std::vector<cv::Vec3b> vocPalette() {
  std::vector<cv::Vec3b> palette(256);
  for (int i = 0; i < 256; ++i) {
    int r = 0, g = 0, b = 0, c = i;
    for (int j = 0; j < 8; ++j) {
      r |= ((c >> 0) & 1) << (7 - j);
      g |= ((c >> 1) & 1) << (7 - j);
      b |= ((c >> 2) & 1) << (7 - j);
      c >>= 3;
    }
    palette[static_cast<std::size_t>(i)] = cv::Vec3b(static_cast<unsigned char>(r), static_cast<unsigned char>(g),
                                                     static_cast<unsigned char>(b));
  }
  return palette;
}

const std::vector<ColourClass>& digiheadCvatClasses() {
  static const std::vector<ColourClass> classes = {
      {"background", {0, 0, 0}}, {"safe", {0, 255, 0}}, {"unsafe", {255, 0, 0}}};
  return classes;
}

std::string cvatLabelmapText(const std::vector<ColourClass>& classes) {
  std::ostringstream s;
  s << "# label:color_rgb:parts:actions\n";
  for (const ColourClass& c : classes)
    s << c.name << ":" << int(c.rgb[0]) << "," << int(c.rgb[1]) << "," << int(c.rgb[2]) << "::\n";
  return s.str();
}

namespace {

std::string trim(std::string_view s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return std::string(s.substr(a, b - a));
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t at = s.find(sep, start);
    parts.push_back(s.substr(start, at == std::string::npos ? std::string::npos : at - start));
    if (at == std::string::npos) return parts;
    start = at + 1;
  }
}

}  // namespace

std::vector<ColourClass> readCvatLabelmap(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), "", "cannot be opened (a CVAT mask export holds labelmap.txt)");
  std::vector<ColourClass> classes;
  std::set<std::string> names;
  std::set<int> colours;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::string where = "line " + std::to_string(number);
    const std::vector<std::string> fields = split(t, ':');
    if (fields.size() < 2 || trim(fields[0]).empty())
      throw InputError(path.string(), where, "is not 'name:R,G,B:parts:actions'");
    const std::vector<std::string> rgb = split(fields[1], ',');
    if (rgb.size() != 3) throw InputError(path.string(), where, "colour '" + fields[1] + "' is not R,G,B");
    cv::Vec3b colour;
    for (int k = 0; k < 3; ++k) {
      const std::string v = trim(rgb[static_cast<std::size_t>(k)]);
      std::size_t used = 0;
      int value = -1;
      try {
        value = std::stoi(v, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (v.empty() || used != v.size() || value < 0 || value > 255)
        throw InputError(path.string(), where, "colour '" + fields[1] + "' is not three integers 0-255");
      colour[k] = static_cast<unsigned char>(value);
    }
    const std::string name = trim(fields[0]);
    if (!names.insert(name).second) throw InputError(path.string(), where, "label '" + name + "' is listed twice");
    if (!colours.insert(colour[0] << 16 | colour[1] << 8 | colour[2]).second)
      throw InputError(path.string(), where, "colour " + fields[1] + " is used by two labels");
    classes.push_back({name, colour});
  }
  if (classes.empty()) throw InputError(path.string(), "", "lists no labels");
  return classes;
}

std::string normalisedClassName(std::string_view name) {
  std::string key;
  for (char c : name)
    if (std::isalnum(static_cast<unsigned char>(c))) key.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  return key;
}

RegionLabel roadSceneDefault(std::string_view className) {
  static const std::set<std::string> unannotated = {"void",        "unlabeled",  "unlabelled",           "unannotated",
                                                    "background", "ignore",      "egovehicle",
                                                    "outofroi",   "rectificationborder"};
  static const std::set<std::string> safe = {"safe",        "road",          "lanemkgsdriv",   "lanemarking",
                                             "lanemarkings", "roadmarking",  "roadmarkings",   "groundmarking",
                                             "groundmarkings", "drivable",   "drivablearea"};
  const std::string key = normalisedClassName(className);
  if (unannotated.count(key)) return kUnannotated;
  if (safe.count(key)) return kSafe;
  return kUnsafe;
}

LabelMapping LabelMapping::read(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), "", "cannot be opened");
  std::stringstream s;
  s << in.rdbuf();
  return parse(s.str(), path.string());
}

LabelMapping LabelMapping::parse(const std::string& text, const std::string& name) {
  LabelMapping m;
  std::istringstream in(text);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (const std::size_t hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    const std::string t = trim(line);
    if (t.empty()) continue;
    const std::string where = "line " + std::to_string(number);
    const std::size_t eq = t.rfind('=');
    if (eq == std::string::npos) throw InputError(name, where, "is not 'class = safe|unsafe|unannotated'");
    const std::string key = trim(t.substr(0, eq));
    const std::string value = normalisedClassName(t.substr(eq + 1));
    RegionLabel label;
    if (value == "safe") label = kSafe;
    else if (value == "unsafe") label = kUnsafe;
    else if (value == "unannotated" || value == "ignore") label = kUnannotated;
    else throw InputError(name, where, "'" + trim(t.substr(eq + 1)) + "' is not safe, unsafe or unannotated");
    if (key.empty()) throw InputError(name, where, "names no class before '='");
    if (key == "*") {
      if (m.m_fallback) throw InputError(name, where, "'*' is given twice");
      m.m_fallback = label;
      continue;
    }
    const std::string k = normalisedClassName(key).empty() ? key : normalisedClassName(key);
    if (!m.m_rules.emplace(k, label).second) throw InputError(name, where, "class '" + key + "' is given twice");
  }
  return m;
}

std::optional<RegionLabel> LabelMapping::lookup(std::string_view name, std::optional<int> id) const {
  if (!name.empty())
    if (auto it = m_rules.find(normalisedClassName(name)); it != m_rules.end()) return it->second;
  if (id)
    if (auto it = m_rules.find(std::to_string(*id)); it != m_rules.end()) return it->second;
  return m_fallback;
}

}  // namespace digihead
