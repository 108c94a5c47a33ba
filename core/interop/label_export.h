#pragma once

#include <cstddef>
#include <filesystem>
#include <vector>

#include "common/progress.h"
#include "interop/label_format.h"

namespace digihead {

/// Which masks an export reads.
enum class LabelSource {
  Hand,  ///< DRIVE/annotations/regions/NNNNNN.png
  Auto,  ///< AUTO/regions/NNNNNN.png (+ AUTO/confidence/NNNNNN.png if present), from `annotate --out AUTO`
  Both,  ///< both, into OUT/hand/ and OUT/auto/
};

struct LabelExportParams {
  std::filesystem::path drive;    ///< the drive (frame size, frame file names, hand annotations)
  std::filesystem::path autoDir;  ///< annotate's --out folder; needed for Auto and Both
  LabelSource source = LabelSource::Hand;
  LabelFormat format = LabelFormat::Coco;  ///< any but Camvid
  std::filesystem::path out;      ///< output folder (created)
  double tolerance = 1.0;         ///< labelme: polygon simplification, pixels (cv::approxPolyDP epsilon)
  bool overwrite = false;         ///< replace files an earlier export left in `out` (default: refuse)
  int workers = 0;                ///< threads; 0 = all cores
  std::size_t batch = 256;        ///< frames in memory at once (bounded memory: never the whole drive)
};

struct LabelExportResult {
  std::size_t frames = 0;  ///< masks exported (both sources counted)
  std::vector<std::filesystem::path> files;  ///< the files written, in order
  double seconds = 0;
};

/// The files an export will write (relative to `p.out`), in order: what
/// exportLabels refuses to replace unless `p.overwrite`.
/// @throws InputError if the drive or a source folder cannot be read
std::vector<std::filesystem::path> labelExportFiles(const LabelExportParams& p);

/// Exports the region masks of a drive to another tool's format
/// (docs/formats.md, "Label formats of other tools").
///
/// Streams: `p.batch` frames at a time are read, converted in parallel and
/// written in frame order (COCO's JSON is written as it goes), so memory does
/// not grow with the drive. Every file is staged and moved into `p.out` only
/// when all are whole (StagedOutput): on an error or a stop nothing is left.
/// @throws InputError (a mask that is unreadable or not of the frame size,
///         named with its file; files to replace without `overwrite`),
///         OutputError, JobCancelled
LabelExportResult exportLabels(const LabelExportParams& p, const JobControl& job = {});

}  // namespace digihead
