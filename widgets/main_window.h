#pragma once

#include <QMainWindow>
#include <memory>
#include <optional>

#include "drive/drive.h"
#include "drive/frame_cache.h"

class QLabel;
class QSlider;

namespace digihead {

class FrameView;

/// The workbench's main window: opens a drive and walks its frames.
class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  /// Opens a drive; on failure shows an error dialog (unless `quiet`) and returns false.
  bool openDrive(const QString& dir, bool quiet = false);
  int currentFrame() const { return m_frame; }
  void showFrame(int frame);
  const Drive* drive() const { return m_drive ? &*m_drive : nullptr; }
  FrameView* frameView() const { return m_view; }
  QString lastError() const { return m_lastError; }

 protected:
  void keyPressEvent(QKeyEvent* e) override;

 private:
  void chooseDrive();
  void step(int frames);

  std::optional<Drive> m_drive;
  std::unique_ptr<FrameCache> m_cache;
  FrameView* m_view = nullptr;
  QSlider* m_slider = nullptr;
  QLabel* m_status = nullptr;
  int m_frame = 0;
  QString m_lastError;
};

}  // namespace digihead
