// Export speed and memory of `digihead-cli export` (docs/formats.md, "Label
// formats of other tools"): COCO and CVAT masks of a 640×480 drive of N and
// then 4N frames, frames/s and the peak resident memory of each run. Memory
// flat in drive length means the 4N peak is about the N peak.
//
//   build-bench/benchmarks/digihead_interop_export [--frames N] [--workers W] [--size WxH]
//
// The drive is made in a temporary folder: one frame image and 16 different
// masks, hard-linked to every frame (the export reads each file as if distinct).
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>
#include <sys/resource.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "bench/peak_memory.h"
#include "common/image_allocator.h"
#include "common/opencv_threads.h"
#include "drive/annotation_store.h"
#include "drive/drive.h"
#include "drive/frame_file_name.h"
#include "interop/label_export.h"

namespace fs = std::filesystem;
using namespace digihead;

namespace {

// CPU seconds of the process (all threads): frames per CPU-second does not
// depend on what else the machine runs, frames/s does.
double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

cv::Mat benchMask(cv::Size size, int k) {
  cv::Mat m(size, CV_8UC1, cv::Scalar(0));
  m(cv::Rect(0, size.height / 2, size.width, size.height / 2)).setTo(1);
  cv::circle(m, {size.width / 2 + 9 * k, size.height * 3 / 4}, size.height / 8, cv::Scalar(2), cv::FILLED);
  cv::rectangle(m, cv::Rect(20 + 5 * k, size.height / 2 - 40, 60, 80), cv::Scalar(2), cv::FILLED);
  cv::line(m, {size.width / 3, size.height - 1}, {size.width / 2 - k, size.height / 2}, cv::Scalar(0), 6);
  return m;
}

void makeDrive(const fs::path& dir, int frames, cv::Size size) {
  fs::remove_all(dir);
  fs::create_directories(dir / "frames");
  Drive d = Drive::create(dir, "bench", 30);
  d.setFramesPattern("frames/%06d.png");
  d.save();
  cv::Mat image(size, CV_8UC3, cv::Scalar(90, 120, 150));
  cv::imwrite((dir / "frames" / "source.png").string(), image);
  const AnnotationStore store(dir / "annotations");
  for (int k = 0; k < 16; ++k) store.writeMask(1000000 + k, benchMask(size, k));
  for (int f = 0; f < frames; ++f) {
    fs::create_hard_link(dir / "frames" / "source.png", dir / "frames" / frameFileName(f, "png"));
    fs::create_hard_link(store.maskPath(1000000 + f % 16), store.maskPath(f));
  }
  fs::remove(dir / "frames" / "source.png");
  for (int k = 0; k < 16; ++k) fs::remove(store.maskPath(1000000 + k));
}

}  // namespace

int main(int argc, char** argv) {
  tuneAllocatorForImages();
  keepOpenCvOnCallingThread();
  CLI::App app("Export speed and memory of the COCO and CVAT label exports");
  int frames = 1000, workers = 2;
  std::string sizeText = "640x480";
  bool all = false;
  app.add_option("--frames", frames, "N (the second run has 4N)")->capture_default_str();
  app.add_option("--workers", workers, "Threads")->capture_default_str();
  app.add_option("--size", sizeText, "Frame size WxH")->capture_default_str();
  app.add_flag("--all", all, "Also voc, cityscapes and labelme");
  CLI11_PARSE(app, argc, argv);
  cv::Size size;
  if (std::sscanf(sizeText.c_str(), "%dx%d", &size.width, &size.height) != 2) return 2;

  const fs::path root = fs::temp_directory_path() / ("digihead-interop-bench-" + std::to_string(::getpid()));
  std::printf("%-10s  %6s  %7s  %8s  %11s  %8s  %8s   (%dx%d, %d workers)\n", "format", "frames", "seconds", "frames/s",
              "frames/cpu-s", "base MiB", "peak MiB", size.width, size.height, workers);
  for (int n : {frames, 4 * frames}) {
    makeDrive(root / "drive", n, size);
    std::vector<LabelFormat> formats = {LabelFormat::Coco, LabelFormat::Cvat};
    if (all) formats.insert(formats.end(), {LabelFormat::Voc, LabelFormat::Cityscapes, LabelFormat::Labelme});
    for (LabelFormat f : formats) {
      LabelExportParams p;
      p.drive = root / "drive";
      p.format = f;
      p.out = root / ("out-" + labelFormatName(f));
      p.workers = workers;
      fs::remove_all(p.out);
      PeakMemory::reset();
      const double base = PeakMemory::currentMiB(), cpu0 = cpuSeconds();
      const LabelExportResult r = exportLabels(p);
      const double cpu = cpuSeconds() - cpu0;
      std::printf("%-10s  %6zu  %7.2f  %8.0f  %11.0f  %8.1f  %8.1f\n", labelFormatName(f).c_str(), r.frames, r.seconds,
                  static_cast<double>(r.frames) / r.seconds, static_cast<double>(r.frames) / cpu, base, PeakMemory::peakMiB());
      fs::remove_all(p.out);
    }
  }
  fs::remove_all(root);
  return 0;
}
