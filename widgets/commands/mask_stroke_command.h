#pragma once

#include <QRect>
#include <QUndoCommand>
#include <functional>

#include <opencv2/core/mat.hpp>

namespace digihead {

/// One crayon action on a region mask (a stroke, a fill, a copied mask):
/// the pixels of the changed rectangle only, before and after. The canvas
/// has already painted the stroke when this is pushed, so the first redo()
/// is skipped (Pencil2D's BitmapReplaceCommand).
class MaskStrokeCommand : public QUndoCommand {
 public:
  /// Writes `pixels` (CV_8UC1, rect-sized) into the mask at `rect`.
  using Apply = std::function<void(const QRect& rect, const cv::Mat& pixels)>;

  MaskStrokeCommand(Apply apply, const QRect& rect, cv::Mat before, cv::Mat after, const QString& text,
                    QUndoCommand* parent = nullptr);

  void redo() override;
  void undo() override;
  const QRect& rect() const { return m_rect; }
  /// Bytes held (tests check that only the dirty rectangle is stored).
  std::size_t storedBytes() const { return m_before.total() + m_after.total(); }

 private:
  Apply m_apply;
  QRect m_rect;
  cv::Mat m_before;
  cv::Mat m_after;
  bool m_firstRedo = true;
};

}  // namespace digihead
