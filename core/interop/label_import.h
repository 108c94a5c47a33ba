#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "common/progress.h"
#include "interop/label_format.h"

namespace digihead {

struct LabelImportParams {
  LabelFormat format = LabelFormat::Camvid;
  /// Where the labels are: a folder of label images (camvid, cityscapes; voc
  /// and cvat: the folder holding SegmentationClass/, or that folder itself),
  /// a folder of labelme JSON files, or a COCO instances JSON file.
  std::filesystem::path from;
  /// The drive whose frames the labels belong to: masks go into its
  /// annotations/regions/ (they are hand-made labels); each must have the
  /// frame size and belong to a frame the drive has. The drive is locked
  /// (DriveLock) for the import: refused while a workbench has it open.
  /// Exactly one of drive / out.
  std::filesystem::path drive;
  /// Instead of a drive: masks go into OUT/regions/ (no frame checks).
  std::filesystem::path out;
  std::filesystem::path mapping;  ///< a mapping file (LabelMapping); empty = the defaults
  /// A CSV `source,frame` naming each label file's frame (by file name or
  /// stem); empty = numeric stems are frame numbers, otherwise the files in
  /// natural order take the drive's frames in order (0, 1, … for OUT).
  std::filesystem::path names;
  bool overwrite = false;  ///< replace existing masks (default: refuse, naming them)
  /// Take the drive's lock for the import; false only for a caller that holds
  /// it already (the workbench importing into the drive it has open).
  bool lockDrive = true;
  int workers = 0;         ///< threads; 0 = all cores
  std::size_t batch = 256;  ///< label files in memory at once
};

struct LabelImportResult {
  std::size_t masks = 0;
  std::filesystem::path namesCsv;  ///< the frame-name mapping written beside the masks
  std::size_t pixels[3] = {0, 0, 0};  ///< unannotated, safe, unsafe pixels over all masks
  double seconds = 0;
};

/// The file name's stem that a label file is matched to its frame by: the
/// name without extension and without the suffixes label sets add
/// (`_gtFine_labelIds`, `_gtCoarse_labelIds`, `_labelIds`, CamVid's `_L`).
std::string labelStem(const std::string& fileName);

/// True if `a` sorts before `b` in natural order: runs of digits compare as
/// numbers ("img2" < "img10"), everything else by character.
bool naturalLess(const std::string& a, const std::string& b);

/// Imports label masks of another tool as DigiHead region masks (values
/// 0/1/2; docs/formats.md, "Importing labels"). Each class is mapped by the
/// mapping file, else by the road-scene defaults (roadSceneDefault). Writes
/// the masks and `label_names.csv` (source file → frame) beside the regions
/// folder; everything is staged and moved into place only once every label
/// file converted, so bad input leaves nothing.
/// @throws InputError naming the file (and pixel, line or key): an unknown
///         colour or id, a size other than the frames', a frame the drive
///         lacks, malformed JSON or labelmap, masks that exist without `overwrite`;
///         OutputError; JobCancelled
LabelImportResult importLabels(const LabelImportParams& p, const JobControl& job = {});

}  // namespace digihead
