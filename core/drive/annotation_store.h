#pragma once

#include "drive/atomic_file.h"

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace digihead {

/// Values of a region mask (8-bit, one channel, frame-sized).
enum RegionLabel : unsigned char { kUnannotated = 0, kSafe = 1, kUnsafe = 2 };

/// A hand-placed (or true) movement dot: where the content at the centre of
/// frame t−lag is seen in frame t, in pixel coordinates of frame t (pixel
/// centres on integers; see imageCentre()).
struct MovementDot {
  int frame = 0;
  double x = 0;
  double y = 0;
  std::vector<double> extras;  ///< values of the file's extra columns, in order
};

/// The movement dots of a drive (`movement.csv`: header `frame,dot_x,dot_y[,extra…]`).
class MovementDots {
 public:
  /// @param frameSize if given, dots outside the frame are an error
  /// @throws InputError naming the file and line (bad cell, duplicate frame, dot outside)
  static MovementDots read(const std::filesystem::path& path, std::optional<cv::Size> frameSize = std::nullopt);
  void write(const std::filesystem::path& path) const;

  const std::map<int, MovementDot>& dots() const { return m_dots; }
  const std::vector<std::string>& extraColumns() const { return m_extraColumns; }
  void setExtraColumns(std::vector<std::string> c) { m_extraColumns = std::move(c); }
  const MovementDot* find(int frame) const;
  void set(MovementDot d);
  bool remove(int frame) { return m_dots.erase(frame) > 0; }
  std::size_t size() const { return m_dots.size(); }

 private:
  std::vector<std::string> m_extraColumns;
  std::map<int, MovementDot> m_dots;
};

/// Reads a region mask and checks it is 8-bit single-channel, of `expected`
/// size (if non-empty) and holds only 0, 1 and 2.
/// @throws InputError naming the file (and the first bad pixel)
cv::Mat readRegionMask(const std::filesystem::path& path, cv::Size expected = {});
/// Checks the values and writes a PNG atomically.
void writeRegionMask(const std::filesystem::path& path, const cv::Mat& mask, int pngCompression = 3,
                     WriteDurability durability = WriteDurability::Durable);
/// Throws std::invalid_argument if `mask` is not CV_8UC1 with values ≤ 2.
void validateRegionMask(const cv::Mat& mask, const std::string& name);

/// The annotation files under one folder of a drive: `annotations/` (hand)
/// or `truth/` (exact ground truth), laid out the same way:
///   movement.csv, regions/NNNNNN.png
class AnnotationStore {
 public:
  explicit AnnotationStore(std::filesystem::path root) : m_root(std::move(root)) {}

  const std::filesystem::path& root() const { return m_root; }
  std::filesystem::path movementPath() const { return m_root / "movement.csv"; }
  std::filesystem::path regionsDir() const { return m_root / "regions"; }
  std::filesystem::path maskPath(int frame) const;

  bool hasMovement() const;
  /// An empty set if the file does not exist; errors if it exists but is bad.
  MovementDots readMovement(std::optional<cv::Size> frameSize = std::nullopt) const;
  void writeMovement(const MovementDots& dots) const;

  /// Frame numbers with a region mask, ascending (names that are not NNNNNN.png are ignored).
  std::vector<int> maskFrames() const;
  cv::Mat readMask(int frame, cv::Size expected = {}) const;
  void writeMask(int frame, const cv::Mat& mask, int pngCompression = 3,
                 WriteDurability durability = WriteDurability::Durable) const;

 private:
  std::filesystem::path m_root;
};

}  // namespace digihead
