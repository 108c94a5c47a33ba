#include "interop/label_export.h"

#include <chrono>
#include <cmath>
#include <fstream>
#include <optional>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <tbb/task_arena.h>

#include "common/error.h"
#include "common/parallel_items.h"
#include "drive/annotation_store.h"
#include "drive/drive.h"
#include "drive/frame_file_name.h"
#include "drive/output_guard.h"
#include "interop/coco_rle.h"
#include "interop/label_classes.h"
#include "interop/labelme_shapes.h"
#include "interop/palette_png.h"
#include "interop/staged_output.h"

namespace digihead {

namespace fs = std::filesystem;

namespace {

// One folder of masks to export and where its files go under OUT.
struct SourceSet {
  fs::path masks;       // folder holding regions/
  fs::path prefix;      // "" or "hand" / "auto"
  bool confidence = false;  // confidence/NNNNNN.png may exist
  std::vector<int> frames;
};

std::vector<SourceSet> sourceSets(const LabelExportParams& p) {
  if (p.format == LabelFormat::Camvid) throw std::invalid_argument("camvid is an import format only");
  const Drive drive = Drive::open(p.drive);
  std::vector<SourceSet> sets;
  auto add = [&](fs::path root, fs::path prefix, bool confidence) {
    SourceSet s{root, std::move(prefix), confidence, AnnotationStore(root).maskFrames()};
    if (!fs::is_directory(root / "regions"))
      throw InputError((root / "regions").string(), "", "does not exist: there are no masks to export");
    sets.push_back(std::move(s));
  };
  const bool both = p.source == LabelSource::Both;
  if (p.source != LabelSource::Auto) add(drive.annotationsDir(), both ? "hand" : "", false);
  if (p.source != LabelSource::Hand) {
    if (p.autoDir.empty()) throw std::invalid_argument("exporting auto-annotations needs their folder (annotate's --out)");
    add(p.autoDir, both ? "auto" : "", true);
  }
  return sets;
}

// The stem every per-frame file of frame f gets: the frame's own file name
// without extension (000042), so tools pair labels and images by name.
std::string stemOf(int frame) { return frameFileName(frame, "").substr(0, frameFileName(frame, "").size() - 1); }

fs::path perFrameFile(LabelFormat f, int frame) {
  const std::string stem = stemOf(frame);
  switch (f) {
    case LabelFormat::Cvat:
    case LabelFormat::Voc: return fs::path("SegmentationClass") / (stem + ".png");
    case LabelFormat::Cityscapes: return stem + "_gtFine_labelIds.png";
    case LabelFormat::Labelme: return stem + ".json";
    default: return {};
  }
}

std::vector<fs::path> setFiles(LabelFormat f, const SourceSet& s) {
  std::vector<fs::path> files;
  if (f == LabelFormat::Coco) {
    files.push_back(s.prefix / "instances.json");
    return files;
  }
  for (int frame : s.frames) files.push_back(s.prefix / perFrameFile(f, frame));
  if (f == LabelFormat::Cvat) files.push_back(s.prefix / "labelmap.txt");
  if (f == LabelFormat::Cvat || f == LabelFormat::Voc) files.push_back(s.prefix / "ImageSets" / "Segmentation" / "default.txt");
  return files;
}

// Bounding box [x, y, w, h] and area of the set pixels, from the runs alone.
void boxAndArea(const CocoRle& rle, double box[4], std::uint64_t& area) {
  const std::uint64_t h = static_cast<std::uint64_t>(rle.height);
  std::uint64_t at = 0, x0 = UINT64_MAX, x1 = 0, y0 = UINT64_MAX, y1 = 0;
  area = 0;
  for (std::size_t i = 0; i < rle.counts.size(); ++i) {
    const std::uint64_t n = rle.counts[i];
    if (i % 2 == 1 && n > 0) {
      const std::uint64_t first = at, last = at + n - 1;
      area += n;
      x0 = std::min(x0, first / h);
      x1 = std::max(x1, last / h);
      if (first / h == last / h) {
        y0 = std::min(y0, first % h);
        y1 = std::max(y1, last % h);
      } else {  // the run wraps into the next column: it covers both ends of a column
        y0 = 0;
        y1 = h - 1;
      }
    }
    at += n;
  }
  if (area == 0) {
    box[0] = box[1] = box[2] = box[3] = 0;
    return;
  }
  box[0] = static_cast<double>(x0);
  box[1] = static_cast<double>(y0);
  box[2] = static_cast<double>(x1 - x0 + 1);
  box[3] = static_cast<double>(y1 - y0 + 1);
}

// COCO annotations of one frame, as JSON text (each ",\n"-separated entry).
std::string cocoAnnotations(const cv::Mat& mask, const cv::Mat& confidence, int imageId, long long firstId) {
  cv::Mat t;
  cv::transpose(mask, t);
  std::string text;
  for (int category : {1, 2}) {
    const CocoRle rle = encodeCocoRleTransposed(t, static_cast<unsigned char>(category));
    double box[4];
    std::uint64_t area = 0;
    boxAndArea(rle, box, area);
    if (area == 0) continue;
    nlohmann::ordered_json a{{"id", firstId + category - 1},
                             {"image_id", imageId},
                             {"category_id", category},
                             {"segmentation", {{"size", {rle.height, rle.width}}, {"counts", cocoRleToString(rle.counts)}}},
                             {"area", area},
                             {"bbox", {box[0], box[1], box[2], box[3]}},
                             {"iscrowd", 0}};
    if (!confidence.empty()) {
      const double mean = cv::mean(confidence, mask == category)[0] / 255.0;
      a["score"] = std::round(mean * 1e4) / 1e4;
    }
    if (!text.empty()) text += ",\n";
    text += "    " + a.dump();
  }
  return text;
}

std::string labelmeJson(const cv::Mat& mask, double tolerance, const std::string& imagePath) {
  nlohmann::ordered_json shapes = nlohmann::ordered_json::array();
  for (const LabelmeShape& s : maskToLabelmeShapes(mask, tolerance)) {
    nlohmann::ordered_json points = nlohmann::ordered_json::array();
    for (const cv::Point& q : s.points) points.push_back({q.x, q.y});
    shapes.push_back({{"label", s.label},
                      {"points", points},
                      {"group_id", nullptr},
                      {"description", ""},
                      {"shape_type", "polygon"},
                      {"flags", nlohmann::ordered_json::object()}});
  }
  const nlohmann::ordered_json doc{{"version", "5.2.1"},
                                   {"flags", nlohmann::ordered_json::object()},
                                   {"shapes", shapes},
                                   {"imagePath", imagePath},
                                   {"imageData", nullptr},
                                   {"imageHeight", mask.rows},
                                   {"imageWidth", mask.cols}};
  return doc.dump(1) + "\n";
}

cv::Mat lookup(const cv::Mat& mask, const unsigned char values[3]) {
  cv::Mat lut(1, 256, CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < 3; ++v) lut.at<unsigned char>(v) = values[v];
  cv::Mat out;
  cv::LUT(mask, lut, out);
  return out;
}

// CVAT's colours as the palette of an indexed PNG: a reader that expands
// palettes (OpenCV, PIL's convert("RGB"), CVAT's datumaro) sees the colours of
// labelmap.txt, one that keeps indices sees labelmap.txt's order.
std::vector<cv::Vec3b> cvatPalette() {
  std::vector<cv::Vec3b> palette;
  for (const ColourClass& c : digiheadCvatClasses()) palette.push_back(c.rgb);  // background, safe, unsafe: values 0, 1, 2
  return palette;
}

// An output stream staged for commit; every write is checked.
class StagedStream {
 public:
  StagedStream(StagedOutput& staged, const fs::path& relative) : m_name((staged.root() / relative).string()) {
    m_out.open(staged.streamPath(relative), std::ios::binary | std::ios::trunc);
    if (!m_out) throw OutputError(m_name, "cannot be created");
  }
  StagedStream& operator<<(std::string_view text) {
    m_out << text;
    if (!m_out) throw OutputError(m_name, "write failed (disk full?)");
    return *this;
  }
  void close() {
    m_out.close();
    if (!m_out) throw OutputError(m_name, "write failed (disk full?)");
  }

 private:
  std::string m_name;
  std::ofstream m_out;
};

}  // namespace

std::vector<fs::path> labelExportFiles(const LabelExportParams& p) {
  std::vector<fs::path> files;
  for (const SourceSet& s : sourceSets(p))
    for (fs::path& f : setFiles(p.format, s)) files.push_back(std::move(f));
  return files;
}

LabelExportResult exportLabels(const LabelExportParams& p, const JobControl& job) {
  const auto t0 = std::chrono::steady_clock::now();
  if (p.workers < 0) throw std::invalid_argument("workers must be 0 (all cores) or more");
  if (!(p.tolerance >= 0)) throw std::invalid_argument("the polygon tolerance must be 0 or more pixels");
  const Drive drive = Drive::open(p.drive);
  const std::vector<SourceSet> sets = sourceSets(p);
  std::vector<fs::path> readDrives{p.drive};
  checkOutputOutsideDrives(p.out, readDrives);
  LabelExportResult result;
  for (const SourceSet& s : sets)
    for (fs::path& f : setFiles(p.format, s)) result.files.push_back(p.out / f);
  if (!p.overwrite) checkNoFileToReplace(result.files, "--overwrite");

  const std::unique_ptr<FrameSource> frames = drive.openFrames();
  const cv::Size size = frames->frameSize();
  // The images the labels belong to: the drive's frame files by name (a video
  // drive's frames by the name its extracted frames would have).
  std::string imageExtension = "jpg";
  if (!drive.framesPattern().empty()) imageExtension = fs::path(drive.framesPattern()).extension().string().substr(1);
  const fs::path framesDir = drive.framesPattern().empty() ? fs::path() : fs::path(drive.framesPattern()).parent_path();

  std::size_t total = 0;
  for (const SourceSet& s : sets) total += s.frames.size();
  std::size_t done = 0;
  StagedOutput staged(p.out);
  std::optional<tbb::task_arena> arena;
  if (p.workers > 0) arena.emplace(p.workers);

  for (const SourceSet& s : sets) {
    const AnnotationStore store(s.masks);
    std::optional<StagedStream> coco, list;
    if (p.format == LabelFormat::Coco) {
      coco.emplace(staged, s.prefix / "instances.json");
      const nlohmann::ordered_json info{{"description", "DigiHead region masks of " + drive.name()},
                                        {"version", "1.0"},
                                        {"contributor", "DigiHead Workbench"}};
      *coco << "{\n  \"info\": " << info.dump() << ",\n  \"licenses\": [],\n  \"categories\": [\n"
            << "    {\"id\": 1, \"name\": \"safe\", \"supercategory\": \"region\"},\n"
            << "    {\"id\": 2, \"name\": \"unsafe\", \"supercategory\": \"region\"}\n  ],\n  \"images\": [\n";
      for (std::size_t k = 0; k < s.frames.size(); ++k) {
        const nlohmann::ordered_json image{{"id", s.frames[k] + 1},
                                           {"file_name", frameFileName(s.frames[k], imageExtension)},
                                           {"width", size.width},
                                           {"height", size.height}};
        *coco << "    " << image.dump() << (k + 1 < s.frames.size() ? ",\n" : "\n");
      }
      *coco << "  ],\n  \"annotations\": [\n";
    }
    if (p.format == LabelFormat::Cvat || p.format == LabelFormat::Voc)
      list.emplace(staged, s.prefix / "ImageSets" / "Segmentation" / "default.txt");
    if (p.format == LabelFormat::Cvat) staged.write(s.prefix / "labelmap.txt", cvatLabelmapText(digiheadCvatClasses()));
    // labelme's imagePath is relative to its JSON file.
    const fs::path jsonDir = p.out / s.prefix;
    const fs::path imageRoot = framesDir.empty() ? fs::path() : fs::relative(fs::weakly_canonical(drive.dir() / framesDir),
                                                                             fs::weakly_canonical(jsonDir));
    bool firstAnnotation = true;
    const std::vector<cv::Vec3b> voc = vocPalette(), cvat = cvatPalette();

    for (std::size_t begin = 0; begin < s.frames.size(); begin += p.batch) {
      const std::size_t end = std::min(s.frames.size(), begin + p.batch);
      std::vector<std::string> texts(end - begin);
      JobControl batchJob;
      batchJob.stop = job.stop;
      batchJob.progress = [&, base = done](std::size_t d, std::size_t) { job.report(base + d, total); };
      auto work = [&](std::size_t i) {
        const int frame = s.frames[begin + i];
        const cv::Mat mask = store.readMask(frame, size);
        switch (p.format) {
          case LabelFormat::Coco: {
            cv::Mat confidence;
            const fs::path cp = s.masks / "confidence" / frameFileName(frame, "png");
            if (s.confidence && fs::exists(cp)) {
              confidence = cv::imread(cp.string(), cv::IMREAD_UNCHANGED);
              if (confidence.type() != CV_8UC1 || confidence.size() != size)
                throw InputError(cp.string(), "", "is not an 8-bit one-channel PNG of the frame size");
            }
            texts[i] = cocoAnnotations(mask, confidence, frame + 1, 2LL * static_cast<long long>(begin + i) + 1);
            break;
          }
          case LabelFormat::Cvat: staged.write(s.prefix / perFrameFile(p.format, frame), encodePalettePng(mask, cvat)); break;
          case LabelFormat::Voc: {
            const unsigned char values[3] = {kVocVoid, kVocSafe, kVocUnsafe};
            staged.write(s.prefix / perFrameFile(p.format, frame), encodePalettePng(lookup(mask, values), voc));
            break;
          }
          case LabelFormat::Cityscapes: {
            const unsigned char values[3] = {kCityscapesUnlabeled, kCityscapesSafe, kCityscapesUnsafe};
            staged.write(s.prefix / perFrameFile(p.format, frame), encodeGreyPng(lookup(mask, values)));
            break;
          }
          case LabelFormat::Labelme: {
            const std::string imagePath =
                (imageRoot.empty() ? fs::path(frameFileName(frame, imageExtension)) : imageRoot / frameFileName(frame, imageExtension))
                    .generic_string();
            staged.write(s.prefix / perFrameFile(p.format, frame), labelmeJson(mask, p.tolerance, imagePath));
            break;
          }
          case LabelFormat::Camvid: break;
        }
      };
      if (arena) arena->execute([&] { forEachItemInParallel(end - begin, batchJob, work); });
      else forEachItemInParallel(end - begin, batchJob, work);
      for (std::size_t i = 0; i < texts.size(); ++i) {
        if (coco && !texts[i].empty()) {
          *coco << (firstAnnotation ? "" : ",\n") << texts[i];
          firstAnnotation = false;
        }
        if (list) *list << stemOf(s.frames[begin + i]) << "\n";
      }
      done += end - begin;
    }
    if (coco) {
      *coco << (firstAnnotation ? "" : "\n") << "  ]\n}\n";
      coco->close();
    }
    if (list) list->close();
  }
  if (job.stopRequested()) throw JobCancelled{};
  staged.commit();
  result.frames = total;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace digihead
