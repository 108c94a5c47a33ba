#pragma once

#include <QWidget>
#include <functional>
#include <optional>
#include <vector>

#include "drive/annotation_store.h"
#include "views/crayon_canvas.h"

class QLabel;
class QSlider;
class QSpinBox;
class QTimer;
class QToolBar;

namespace digihead {

/// The crayon pane (thesis Figures 3, 35): the canvas plus its tool strip
/// (label tools, brush size, fill, opacity). Owns the saving of region masks:
/// a frame's mask is written to annotations/regions/NNNNNN.png (atomically,
/// through AnnotationStore) by save() or when the user moves to another frame;
/// until then a recovery copy is written every few seconds to
/// annotations/recovery/regions/NNNNNN.png so a crash loses at most that much
/// work, and the next session offers it back.
class CrayonPane : public QWidget {
  Q_OBJECT
 public:
  explicit CrayonPane(QWidget* parent = nullptr);
  ~CrayonPane() override;

  /// `store` = the drive's annotations; `recovery` = where unsaved work is
  /// parked. Saves nothing: call saveIfModified() first.
  void setStore(std::optional<AnnotationStore> store, std::optional<AnnotationStore> recovery, QSize frameSize);
  /// Shows `frame`, saving the previous frame's changes first (if that save
  /// fails, they are written to the recovery copy). The current frame again
  /// keeps its unsaved changes. `image` may be null (missing frame).
  void setFrame(int frame, const QImage& image);
  int frame() const { return m_frame; }
  CrayonCanvas* canvas() const { return m_canvas; }
  QUndoStack* undoStack() const { return m_canvas->undoStack(); }
  QToolBar* toolBar() const { return m_toolBar; }
  QSlider* opacitySlider() const { return m_opacity; }

  bool hasUnsavedChanges() const;
  /// The frame's hand mask is on disk as this pane last loaded or saved it
  /// (the status line and the auto layer ask this, not the disk, at each step).
  bool hasSavedMask() const { return m_maskSaved; }
  /// Writes the mask of the current frame; false (and saveFailed()) on error.
  bool save();
  bool saveIfModified() { return hasUnsavedChanges() ? save() : true; }
  /// Forgets the current frame's unsaved changes and its recovery copy.
  void discardChanges();

  /// Copies the mask of the nearest earlier frame that has one (one undo step).
  bool copyPreviousMask();
  /// The nearest earlier frame with a saved mask, or −1.
  int previousMaskFrame() const;
  /// Carries the nearest earlier mask to this frame shifted sideways by
  /// `shiftBetween(thatFrame, thisFrame)` frame pixels (positive = right, as the
  /// content moves when shiftX > 0), rounded to whole pixels; vacated pixels are
  /// unannotated. One undo step; false if there is no earlier mask.
  bool carryPreviousMask(const std::function<double(int from, int to)>& shiftBetween);
  /// Replaces the mask with `mask` (CV_8UC1 labels of the frame size) as one undo step.
  bool startFrom(const cv::Mat& mask, const QString& what);

  /// Frames with a recovery copy left by an earlier session.
  std::vector<int> recoverableFrames() const;
  /// Loads frame's recovery copy as unsaved work (call after setFrame(frame)).
  bool restoreRecovery();
  void discardRecovery();
  /// Writes the recovery copy now if there is unsaved work (the timer calls this).
  void writeRecovery();
  void setRecoveryInterval(int ms);

  void setBrushSize(int px);
  void setOverlayOpacity(double opacity);

 signals:
  void masksChanged();  ///< the set of frames with a saved mask changed
  void saveFailed(const QString& message);
  void brushSizeChanged(int px);
  void overlayOpacityChanged(double opacity);

 private:
  void updateInfo();
  void removeRecoveryFile(int frame);

  std::optional<AnnotationStore> m_store;
  std::optional<AnnotationStore> m_recovery;
  QSize m_frameSize;
  int m_frame = 0;
  bool m_recoveryWritten = false;
  bool m_recoveryOwned = false;  // this pane wrote the current frame's recovery copy
  bool m_maskSaved = false;      // hasSavedMask()
  CrayonCanvas* m_canvas;
  QToolBar* m_toolBar;
  QSpinBox* m_brush;
  QSlider* m_opacity;
  QLabel* m_info;
  QTimer* m_recoveryTimer;
};

}  // namespace digihead
