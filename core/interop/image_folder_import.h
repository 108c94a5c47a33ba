#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

#include "common/progress.h"

namespace digihead {

/// A drive from a plain folder of images (`digihead-cli import --images DIR`).
struct ImageFolderImportParams {
  std::filesystem::path images;  ///< the folder: .jpg/.jpeg/.png files, any names
  std::filesystem::path out;     ///< the new drive folder (must not hold files yet)
  std::string name;              ///< drive name (default: the folder's name)
  double fps = 30;
};

struct ImageFolderImportResult {
  std::size_t frames = 0;
  std::filesystem::path namesCsv;  ///< OUT/frame_names.csv: source,frame
};

/// Makes a drive whose frame k is the k-th image of the folder in natural
/// order (naturalLess: img2 before img10). The images are hard-linked into
/// OUT/frames/NNNNNN.EXT (copied where a link is impossible), never
/// re-encoded; OUT/frame_names.csv records which source became which frame,
/// the mapping `import-labels --names` takes. Every image must have the same
/// extension (.jpg and .jpeg count as one), so one frames pattern serves.
/// @throws InputError (no images, mixed extensions), OutputError, JobCancelled
ImageFolderImportResult importImageFolder(const ImageFolderImportParams& p, const JobControl& job = {});

}  // namespace digihead
