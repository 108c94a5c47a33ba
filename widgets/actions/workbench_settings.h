#pragma once

#include <QByteArray>
#include <QObject>
#include <QSettings>
#include <QString>
#include <QStringList>
#include <memory>

#include "movement/movement_classifier.h"

namespace digihead {

/// Every persisted preference of the workbench, typed, with its default, in
/// one place. Keys are constants so a setting is spelt once. Setters store
/// immediately and emit changed(key) so panes can follow.
class WorkbenchSettings : public QObject {
  Q_OBJECT
 public:
  static constexpr const char* kClassCentreWidth = "movement/classCentreWidth";
  static constexpr const char* kClassSideWidth = "movement/classSideWidth";
  static constexpr const char* kClassBandsPerSide = "movement/classBandsPerSide";
  static constexpr const char* kCellSize = "grids/cellSize";
  static constexpr const char* kBrushSize = "crayon/brushSize";
  static constexpr const char* kOverlayOpacity = "crayon/overlayOpacity";
  static constexpr const char* kWindowGeometry = "window/geometry";
  static constexpr const char* kWindowState = "window/state";
  static constexpr const char* kRecentDrives = "drives/recent";

  static constexpr int kMaxRecentDrives = 8;
  static constexpr int kMinBrushSize = 1;
  static constexpr int kMaxBrushSize = 200;

  /// The user's settings (QSettings with the application's organisation/name).
  explicit WorkbenchSettings(QObject* parent = nullptr);
  /// Settings kept in an INI file (tests, portable installs).
  explicit WorkbenchSettings(const QString& iniFile, QObject* parent = nullptr);
  ~WorkbenchSettings() override;

  /// Movement-class bands, in pixels of a frame `referenceWidth` (640) wide.
  MovementClassifier::Options classBands() const;
  void setClassBands(const MovementClassifier::Options& o);

  /// PGrid cell edge in pixels (square cells).
  int cellSize() const;
  void setCellSize(int px);

  /// Crayon brush diameter in frame pixels, clamped to [kMinBrushSize, kMaxBrushSize].
  int brushSize() const;
  void setBrushSize(int px);

  /// Opacity of the region fill, 0 (outlines only) … 1 (opaque).
  double overlayOpacity() const;
  void setOverlayOpacity(double opacity);

  QByteArray windowGeometry() const;
  void setWindowGeometry(const QByteArray& g);
  QByteArray windowState() const;
  void setWindowState(const QByteArray& s);

  /// Most recent first, without duplicates, at most kMaxRecentDrives.
  QStringList recentDrives() const;
  /// Moves `dir` to the front of the recent list.
  void addRecentDrive(const QString& dir);
  void removeRecentDrive(const QString& dir);

  void sync();

 signals:
  void changed(const QString& key);

 private:
  void store(const char* key, const QVariant& value);
  std::unique_ptr<QSettings> m_settings;
};

}  // namespace digihead
