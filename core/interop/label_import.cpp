#include "interop/label_import.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <atomic>
#include <chrono>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <unordered_map>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <tbb/task_arena.h>

#include "common/error.h"
#include "common/parallel_items.h"
#include "drive/annotation_store.h"
#include "drive/csv_table.h"
#include "drive/drive.h"
#include "drive/drive_lock.h"
#include "drive/frame_file_name.h"
#include "drive/output_guard.h"
#include "interop/coco_rle.h"
#include "interop/label_classes.h"
#include "interop/labelme_shapes.h"
#include "interop/palette_png.h"
#include "interop/staged_output.h"

namespace digihead {

namespace fs = std::filesystem;

std::string labelStem(const std::string& fileName) {
  std::string stem = fs::path(fileName).stem().string();
  for (const char* suffix : {"_gtFine_labelIds", "_gtCoarse_labelIds", "_labelIds", "_L"}) {
    const std::string s = suffix;
    if (stem.size() > s.size() && stem.compare(stem.size() - s.size(), s.size(), s) == 0) return stem.substr(0, stem.size() - s.size());
  }
  return stem;
}

bool naturalLess(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  auto digit = [](char c) { return c >= '0' && c <= '9'; };
  while (i < a.size() && j < b.size()) {
    if (digit(a[i]) && digit(b[j])) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && digit(a[ie])) ++ie;
      while (je < b.size() && digit(b[je])) ++je;
      // Compare the numbers without converting (any length): skip leading zeros, then length, then digits.
      std::size_t ia = i, jb = j;
      while (ia + 1 < ie && a[ia] == '0') ++ia;
      while (jb + 1 < je && b[jb] == '0') ++jb;
      if (ie - ia != je - jb) return ie - ia < je - jb;
      if (const int c = a.compare(ia, ie - ia, b, jb, je - jb); c != 0) return c < 0;
      if (ie - i != je - j) return ie - i < je - j;  // "02" after "2": a stable tie-break
      i = ie;
      j = je;
      continue;
    }
    if (a[i] != b[j]) return a[i] < b[j];
    ++i;
    ++j;
  }
  return a.size() - i < b.size() - j;
}

namespace {

// One label file (or COCO image entry) and the frame it becomes.
struct LabelItem {
  std::string source;      // file name (or COCO file_name)
  fs::path path;           // the file ("" for COCO)
  std::size_t cocoImage = 0;  // index into the COCO images
  int frame = -1;
};

// A class's label, by the mapping file and then the road-scene defaults.
class ClassResolver {
 public:
  explicit ClassResolver(LabelMapping mapping) : m_mapping(std::move(mapping)) {}

  // The label of a class, or nullopt if nothing maps it.
  std::optional<RegionLabel> byName(const std::string& name, std::optional<int> id = std::nullopt) const {
    if (auto m = m_mapping.lookup(name, id)) return m;
    if (!name.empty()) return roadSceneDefault(name);
    return std::nullopt;
  }
  // VOC indices have no names: DigiHead's own export convention is the default.
  std::optional<RegionLabel> vocIndex(int index) const {
    if (auto m = m_mapping.lookup("", index)) return m;
    if (index == 0 || index == kVocVoid) return kUnannotated;
    if (index == kVocSafe) return kSafe;
    if (index == kVocUnsafe) return kUnsafe;
    return std::nullopt;
  }

 private:
  LabelMapping m_mapping;
};

std::string pixelAt(int x, int y) { return "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ")"; }

std::string rgbText(const cv::Vec3b& rgb) {
  return std::to_string(rgb[0]) + "," + std::to_string(rgb[1]) + "," + std::to_string(rgb[2]);
}

// Colour label image (read BGR) → mask, each colour through `classes`.
cv::Mat fromColours(const fs::path& file, const std::vector<ColourClass>& classes, const ClassResolver& resolve,
                    const std::string& listName) {
  const cv::Mat bgr = cv::imread(file.string(), cv::IMREAD_COLOR);
  if (bgr.empty()) throw InputError(file.string(), "", "cannot be read as an image");
  std::unordered_map<int, unsigned char> labels;
  for (const ColourClass& c : classes)
    if (auto l = resolve.byName(c.name)) labels[c.rgb[0] << 16 | c.rgb[1] << 8 | c.rgb[2]] = *l;
  cv::Mat mask(bgr.size(), CV_8UC1);
  int lastKey = -1;
  unsigned char lastLabel = 0;
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* p = bgr.ptr<cv::Vec3b>(y);
    unsigned char* m = mask.ptr<unsigned char>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      const int key = p[x][2] << 16 | p[x][1] << 8 | p[x][0];
      if (key != lastKey) {
        const auto it = labels.find(key);
        if (it == labels.end())
          throw InputError(file.string(), pixelAt(x, y),
                           "colour " + rgbText({p[x][2], p[x][1], p[x][0]}) + " (R,G,B) is not a class of " + listName);
        lastKey = key;
        lastLabel = it->second;
      }
      m[x] = lastLabel;
    }
  }
  return mask;
}

// Index image (label ids or palette indices) → mask through a 256-entry table (-1: unknown).
cv::Mat fromIndices(const fs::path& file, const cv::Mat& indices, const std::array<int, 256>& table, const std::string& what) {
  cv::Mat mask(indices.size(), CV_8UC1);
  for (int y = 0; y < indices.rows; ++y) {
    const unsigned char* p = indices.ptr<unsigned char>(y);
    unsigned char* m = mask.ptr<unsigned char>(y);
    for (int x = 0; x < indices.cols; ++x) {
      const int l = table[p[x]];
      if (l < 0) throw InputError(file.string(), pixelAt(x, y), what + " " + std::to_string(p[x]) + " has no class: add it to the mapping file");
      m[x] = static_cast<unsigned char>(l);
    }
  }
  return mask;
}

nlohmann::json readJson(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), "", "cannot be opened");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(file.string(), "byte " + std::to_string(e.byte), std::string("is not valid JSON: ") + e.what());
  }
}

// A required member of a JSON object, checked for type, naming the place.
const nlohmann::json& member(const nlohmann::json& j, const char* key, nlohmann::json::value_t type, const fs::path& file,
                             const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw InputError(file.string(), where, std::string("has no '") + key + "'");
  const nlohmann::json& v = j.at(key);
  const bool number = type == nlohmann::json::value_t::number_integer && (v.is_number_integer() || v.is_number_unsigned());
  if (!number && v.type() != type && !(type == nlohmann::json::value_t::number_float && v.is_number()))
    throw InputError(file.string(), where, std::string("'") + key + "' has the wrong type");
  return v;
}

void checkSize(const fs::path& file, cv::Size got, cv::Size expected) {
  if (expected.area() > 0 && got != expected)
    throw InputError(file.string(), "", std::to_string(got.width) + "×" + std::to_string(got.height) +
                                            " does not match the drive's frames (" + std::to_string(expected.width) + "×" +
                                            std::to_string(expected.height) + ")");
}

struct Coco {
  nlohmann::json doc;
  std::map<long long, std::optional<RegionLabel>> categories;  // id → label
  std::vector<std::vector<std::size_t>> annotationsOf;        // per image index
};

Coco readCoco(const fs::path& file, const ClassResolver& resolve) {
  Coco c;
  c.doc = readJson(file);
  using vt = nlohmann::json::value_t;
  const nlohmann::json& images = member(c.doc, "images", vt::array, file, "");
  const nlohmann::json& annotations = member(c.doc, "annotations", vt::array, file, "");
  const nlohmann::json& categories = member(c.doc, "categories", vt::array, file, "");
  for (std::size_t k = 0; k < categories.size(); ++k) {
    const std::string where = "categories[" + std::to_string(k) + "]";
    const long long id = member(categories[k], "id", vt::number_integer, file, where).get<long long>();
    const std::string name = member(categories[k], "name", vt::string, file, where).get<std::string>();
    c.categories[id] = resolve.byName(name, static_cast<int>(id));
  }
  std::map<long long, std::size_t> imageIndex;
  for (std::size_t k = 0; k < images.size(); ++k) {
    const std::string where = "images[" + std::to_string(k) + "]";
    const long long id = member(images[k], "id", vt::number_integer, file, where).get<long long>();
    member(images[k], "file_name", vt::string, file, where);
    member(images[k], "width", vt::number_integer, file, where);
    member(images[k], "height", vt::number_integer, file, where);
    if (!imageIndex.emplace(id, k).second) throw InputError(file.string(), where, "image id " + std::to_string(id) + " is used twice");
  }
  c.annotationsOf.resize(images.size());
  for (std::size_t k = 0; k < annotations.size(); ++k) {
    const std::string where = "annotations[" + std::to_string(k) + "]";
    const long long image = member(annotations[k], "image_id", vt::number_integer, file, where).get<long long>();
    const long long category = member(annotations[k], "category_id", vt::number_integer, file, where).get<long long>();
    member(annotations[k], "segmentation", vt::object, file, where);
    const auto it = imageIndex.find(image);
    if (it == imageIndex.end()) throw InputError(file.string(), where, "image_id " + std::to_string(image) + " is not an image of the file");
    if (!c.categories.count(category))
      throw InputError(file.string(), where, "category_id " + std::to_string(category) + " is not a category of the file");
    c.annotationsOf[it->second].push_back(k);
  }
  return c;
}

cv::Mat cocoMask(const Coco& c, std::size_t image, const fs::path& file) {
  using vt = nlohmann::json::value_t;
  const nlohmann::json& img = c.doc["images"][image];
  const int w = img["width"].get<int>(), h = img["height"].get<int>();
  if (w <= 0 || h <= 0 || w > 32768 || h > 32768)
    throw InputError(file.string(), "images[" + std::to_string(image) + "]", "has an impossible size");
  cv::Mat mask(h, w, CV_8UC1, cv::Scalar(0));
  for (std::size_t k : c.annotationsOf[image]) {
    const nlohmann::json& a = c.doc["annotations"][k];
    const std::string where = "annotations[" + std::to_string(k) + "]";
    const std::optional<RegionLabel> label = c.categories.at(a["category_id"].get<long long>());
    if (!label) throw InputError(file.string(), where, "its category has no class: add it to the mapping file");
    const nlohmann::json& seg = a["segmentation"];
    const nlohmann::json& size = member(seg, "size", vt::array, file, where + ".segmentation");
    if (size.size() != 2 || !size[0].is_number_integer() || !size[1].is_number_integer() || size[0].get<int>() != h ||
        size[1].get<int>() != w)
      throw InputError(file.string(), where + ".segmentation.size", "is not [height, width] of its image");
    CocoRle rle;
    rle.height = h;
    rle.width = w;
    if (!seg.contains("counts")) throw InputError(file.string(), where + ".segmentation", "has no 'counts'");
    const nlohmann::json& counts = seg["counts"];
    try {
      if (counts.is_string()) rle.counts = cocoRleFromString(counts.get<std::string>());
      else if (counts.is_array())
        for (const nlohmann::json& n : counts) {
          if (!n.is_number_unsigned() && !(n.is_number_integer() && n.get<long long>() >= 0))
            throw std::invalid_argument("a count is not a non-negative integer");
          rle.counts.push_back(n.get<std::uint32_t>());
        }
      else throw std::invalid_argument("'counts' is neither a string nor a list");
      mask.setTo(*label, decodeCocoRle(rle));
    } catch (const std::invalid_argument& e) {
      throw InputError(file.string(), where + ".segmentation.counts", e.what());
    }
  }
  return mask;
}

cv::Mat labelmeMask(const fs::path& file, const ClassResolver& resolve) {
  using vt = nlohmann::json::value_t;
  const nlohmann::json doc = readJson(file);
  const int h = member(doc, "imageHeight", vt::number_integer, file, "").get<int>();
  const int w = member(doc, "imageWidth", vt::number_integer, file, "").get<int>();
  if (w <= 0 || h <= 0 || w > 32768 || h > 32768) throw InputError(file.string(), "", "imageWidth × imageHeight is impossible");
  const nlohmann::json& shapes = member(doc, "shapes", vt::array, file, "");
  std::vector<std::vector<cv::Point>> polygons;
  std::vector<unsigned char> values;
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    const std::string where = "shapes[" + std::to_string(k) + "]";
    const std::string label = member(shapes[k], "label", vt::string, file, where).get<std::string>();
    const std::string type = shapes[k].value("shape_type", std::string("polygon"));
    const nlohmann::json& points = member(shapes[k], "points", vt::array, file, where);
    std::vector<cv::Point> polygon;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const nlohmann::json& q = points[i];
      if (!q.is_array() || q.size() != 2 || !q[0].is_number() || !q[1].is_number())
        throw InputError(file.string(), where + ".points[" + std::to_string(i) + "]", "is not [x, y]");
      polygon.emplace_back(cvRound(q[0].get<double>()), cvRound(q[1].get<double>()));
    }
    if (type == "rectangle" && polygon.size() == 2) {
      const cv::Point a = polygon[0], b = polygon[1];
      polygon = {a, {b.x, a.y}, b, {a.x, b.y}};
    } else if (type != "polygon") {
      throw InputError(file.string(), where, "shape_type '" + type + "' is not polygon or rectangle");
    }
    if (polygon.empty()) continue;
    const std::optional<RegionLabel> l = resolve.byName(label);
    if (!l) throw InputError(file.string(), where, "label '" + label + "' has no class: add it to the mapping file");
    polygons.push_back(std::move(polygon));
    values.push_back(*l);
  }
  return paintLabelmeShapes(polygons, values, {w, h});
}

std::vector<fs::path> filesIn(const fs::path& dir, const std::string& extension) {
  if (!fs::is_directory(dir)) throw InputError(dir.string(), "", "is not a folder");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == extension && e.path().filename().string()[0] != '.') files.push_back(e.path());
  }
  return files;
}

bool allDigits(const std::string& s) {
  return !s.empty() && s.size() <= 9 && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// Gives every item its frame (LabelImportParams::names).
void assignFrames(std::vector<LabelItem>& items, const LabelImportParams& p, const std::vector<int>& driveFrames) {
  std::sort(items.begin(), items.end(), [](const LabelItem& a, const LabelItem& b) { return naturalLess(a.source, b.source); });
  if (!p.names.empty()) {
    const CsvTable t = CsvTable::read(p.names);
    const int sc = t.requireColumn("source"), fc = t.requireColumn("frame");
    std::map<std::string, int> byName;
    for (std::size_t r = 0; r < t.rowCount(); ++r) {
      const long long f = t.integer(r, fc);
      if (f < 0 || f > 99999999) throw InputError(p.names.string(), "line " + std::to_string(t.lineOf(r)), "frame is out of range");
      if (!byName.emplace(t.cell(r, sc), static_cast<int>(f)).second)
        throw InputError(p.names.string(), "line " + std::to_string(t.lineOf(r)), "source '" + t.cell(r, sc) + "' is listed twice");
    }
    for (LabelItem& it : items) {
      auto f = byName.find(it.source);
      if (f == byName.end()) f = byName.find(fs::path(it.source).filename().string());
      if (f == byName.end()) f = byName.find(labelStem(it.source));
      if (f == byName.end()) f = byName.find(fs::path(it.source).stem().string());
      if (f == byName.end())
        throw InputError(p.names.string(), "", "names no frame for '" + it.source + "' (match by file name or stem)");
      it.frame = f->second;
    }
  } else if (std::all_of(items.begin(), items.end(), [](const LabelItem& it) { return allDigits(labelStem(it.source)); })) {
    for (LabelItem& it : items) it.frame = std::stoi(labelStem(it.source));
  } else {
    if (!driveFrames.empty() && items.size() > driveFrames.size())
      throw InputError(p.from.string(), "", std::to_string(items.size()) + " label files but the drive has only " +
                                                std::to_string(driveFrames.size()) + " frames: give --names");
    for (std::size_t k = 0; k < items.size(); ++k) items[k].frame = driveFrames.empty() ? static_cast<int>(k) : driveFrames[k];
  }
  std::map<int, std::string> seen;
  for (const LabelItem& it : items)
    if (auto [at, fresh] = seen.emplace(it.frame, it.source); !fresh)
      throw InputError(p.from.string(), "", "'" + at->second + "' and '" + it.source + "' are both frame " + std::to_string(it.frame));
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") != std::string::npos)
    throw InputError(s, "", "a label file name with a comma, quote or line break cannot go into label_names.csv");
  return s;
}

}  // namespace

LabelImportResult importLabels(const LabelImportParams& p, const JobControl& job) {
  const auto t0 = std::chrono::steady_clock::now();
  if (p.drive.empty() == p.out.empty()) throw std::invalid_argument("give either a drive or an output folder for the masks");
  if (p.workers < 0) throw std::invalid_argument("workers must be 0 (all cores) or more");
  const ClassResolver resolve(p.mapping.empty() ? LabelMapping() : LabelMapping::read(p.mapping));

  cv::Size frameSize;
  std::vector<int> driveFrames;
  fs::path dest;  // holds regions/ and label_names.csv
  std::optional<DriveLock> lock;
  if (!p.drive.empty()) {
    const Drive drive = Drive::open(p.drive);
    // The drive's hand annotations change: not while a workbench edits them.
    if (p.lockDrive) lock.emplace(DriveLock::acquire(drive.dir(), "digihead-cli import-labels"));
    if (lock && !lock->held())
      throw InputError(drive.dir().string(), "", "is open in " + (lock->holder() ? lock->holder()->describe() : std::string("another program")) +
                                                     ": close it there first (drive.lock)");
    const auto frames = drive.openFrames();
    frameSize = frames->frameSize();
    driveFrames = frames->presentFrames();
    dest = drive.annotationsDir();
  } else {
    checkOutputOutsideDrives(p.out, {});
    dest = p.out;
  }

  // The label files, in natural order, and their frames.
  std::vector<LabelItem> items;
  std::vector<ColourClass> cvatClasses;
  std::optional<Coco> coco;
  auto segmentationDir = [&] { return fs::is_directory(p.from / "SegmentationClass") ? p.from / "SegmentationClass" : p.from; };
  switch (p.format) {
    case LabelFormat::Coco: {
      coco = readCoco(p.from, resolve);
      const nlohmann::json& images = coco->doc["images"];
      for (std::size_t k = 0; k < images.size(); ++k) items.push_back({images[k]["file_name"].get<std::string>(), {}, k, -1});
      break;
    }
    case LabelFormat::Cvat:
      cvatClasses = readCvatLabelmap(p.from / "labelmap.txt");
      for (fs::path& f : filesIn(segmentationDir(), ".png")) items.push_back({f.filename().string(), f, 0, -1});
      break;
    case LabelFormat::Voc:
      for (fs::path& f : filesIn(segmentationDir(), ".png")) items.push_back({f.filename().string(), f, 0, -1});
      break;
    case LabelFormat::Cityscapes:
    case LabelFormat::Camvid:
      for (fs::path& f : filesIn(p.from, ".png")) items.push_back({f.filename().string(), f, 0, -1});
      break;
    case LabelFormat::Labelme:
      for (fs::path& f : filesIn(p.from, ".json")) items.push_back({f.filename().string(), f, 0, -1});
      break;
  }
  if (items.empty()) throw InputError(p.from.string(), "", "holds no label files of the " + labelFormatName(p.format) + " format");
  assignFrames(items, p, driveFrames);
  if (!driveFrames.empty())
    for (const LabelItem& it : items)
      if (!std::binary_search(driveFrames.begin(), driveFrames.end(), it.frame))
        throw InputError(it.path.empty() ? p.from.string() : it.path.string(), "",
                         "'" + it.source + "' is frame " + std::to_string(it.frame) + ", which the drive " + p.drive.string() +
                             " does not have (missing image)");

  LabelImportResult result;
  result.namesCsv = dest / "label_names.csv";
  std::vector<fs::path> files;
  for (const LabelItem& it : items) files.push_back(dest / "regions" / frameFileName(it.frame, "png"));
  files.push_back(result.namesCsv);
  if (!p.overwrite) checkNoFileToReplace(files, "--overwrite");

  std::array<int, 256> idTable;
  idTable.fill(-1);
  if (p.format == LabelFormat::Cityscapes)
    for (const CityscapesClass& c : cityscapesClasses())
      if (auto l = resolve.byName(c.name, c.id)) idTable[static_cast<std::size_t>(c.id)] = *l;
  if (p.format == LabelFormat::Voc)
    for (int i = 0; i < 256; ++i)
      if (auto l = resolve.vocIndex(i)) idTable[static_cast<std::size_t>(i)] = *l;

  StagedOutput staged(dest);
  std::optional<tbb::task_arena> arena;
  if (p.workers > 0) arena.emplace(p.workers);
  std::atomic<std::size_t> pixels[3] = {0, 0, 0};
  std::string names = "source,frame\n";
  for (std::size_t begin = 0; begin < items.size(); begin += p.batch) {
    const std::size_t end = std::min(items.size(), begin + p.batch);
    JobControl batchJob;
    batchJob.stop = job.stop;
    batchJob.progress = [&, base = begin](std::size_t d, std::size_t) { job.report(base + d, items.size()); };
    auto work = [&](std::size_t i) {
      const LabelItem& it = items[begin + i];
      cv::Mat mask;
      fs::path file = it.path;
      switch (p.format) {
        case LabelFormat::Coco: mask = cocoMask(*coco, it.cocoImage, p.from); file = p.from; break;
        case LabelFormat::Cvat: mask = fromColours(it.path, cvatClasses, resolve, "labelmap.txt"); break;
        case LabelFormat::Camvid: mask = fromColours(it.path, camvidClasses(), resolve, "CamVid's 32"); break;
        case LabelFormat::Labelme: mask = labelmeMask(it.path, resolve); break;
        case LabelFormat::Voc: mask = fromIndices(it.path, readPalettePng(it.path).indices, idTable, "palette index"); break;
        case LabelFormat::Cityscapes: {
          const cv::Mat ids = cv::imread(it.path.string(), cv::IMREAD_UNCHANGED);
          if (ids.empty()) throw InputError(it.path.string(), "", "cannot be read as an image");
          if (ids.type() != CV_8UC1) throw InputError(it.path.string(), "", "is not an 8-bit one-channel labelIds PNG");
          mask = fromIndices(it.path, ids, idTable, "label id");
          break;
        }
      }
      checkSize(p.format == LabelFormat::Coco ? fs::path(p.from.string() + " (image '" + it.source + "')") : file, mask.size(), frameSize);
      for (int v = 0; v < 3; ++v) pixels[v] += static_cast<std::size_t>(cv::countNonZero(mask == v));
      std::vector<unsigned char> png;
      // The PNG settings of AnnotationStore::writeMask, so a round trip gives the same bytes.
      if (!cv::imencode(".png", mask, png, {cv::IMWRITE_PNG_COMPRESSION, 3})) throw OutputError(it.source, "PNG encoding failed");
      staged.write(fs::path("regions") / frameFileName(it.frame, "png"), png);
    };
    if (arena) arena->execute([&] { forEachItemInParallel(end - begin, batchJob, work); });
    else forEachItemInParallel(end - begin, batchJob, work);
    for (std::size_t i = begin; i < end; ++i) names += csvField(items[i].source) + "," + std::to_string(items[i].frame) + "\n";
  }
  staged.write("label_names.csv", names);
  if (job.stopRequested()) throw JobCancelled{};
  staged.commit();
  result.masks = items.size();
  for (int v = 0; v < 3; ++v) result.pixels[v] = pixels[v];
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace digihead
