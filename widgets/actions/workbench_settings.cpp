#include "actions/workbench_settings.h"

#include <QDir>
#include <algorithm>

namespace digihead {

WorkbenchSettings::WorkbenchSettings(QObject* parent) : QObject(parent), m_settings(std::make_unique<QSettings>()) {}

WorkbenchSettings::WorkbenchSettings(const QString& iniFile, QObject* parent)
    : QObject(parent), m_settings(std::make_unique<QSettings>(iniFile, QSettings::IniFormat)) {}

WorkbenchSettings::~WorkbenchSettings() = default;

void WorkbenchSettings::store(const char* key, const QVariant& value) {
  if (m_settings->value(key) == value) return;
  m_settings->setValue(key, value);
  emit changed(QString::fromLatin1(key));
}

MovementClassifier::Options WorkbenchSettings::classBands() const {
  MovementClassifier::Options o;
  o.centreWidth = m_settings->value(kClassCentreWidth, o.centreWidth).toDouble();
  o.sideWidth = m_settings->value(kClassSideWidth, o.sideWidth).toDouble();
  o.bandsPerSide = m_settings->value(kClassBandsPerSide, o.bandsPerSide).toInt();
  // A hand-edited file must not break the classifier: fall back to the thesis's bands.
  if (!(o.centreWidth > 0) || !(o.sideWidth > 0) || o.bandsPerSide < 1 || o.bandsPerSide > 50)
    return MovementClassifier::Options{};
  return o;
}

void WorkbenchSettings::setClassBands(const MovementClassifier::Options& o) {
  store(kClassCentreWidth, o.centreWidth);
  store(kClassSideWidth, o.sideWidth);
  store(kClassBandsPerSide, o.bandsPerSide);
}

int WorkbenchSettings::cellSize() const { return std::max(1, m_settings->value(kCellSize, 10).toInt()); }
void WorkbenchSettings::setCellSize(int px) { store(kCellSize, std::max(1, px)); }

int WorkbenchSettings::brushSize() const {
  return std::clamp(m_settings->value(kBrushSize, 24).toInt(), kMinBrushSize, kMaxBrushSize);
}
void WorkbenchSettings::setBrushSize(int px) { store(kBrushSize, std::clamp(px, kMinBrushSize, kMaxBrushSize)); }

double WorkbenchSettings::overlayOpacity() const {
  return std::clamp(m_settings->value(kOverlayOpacity, 0.45).toDouble(), 0.0, 1.0);
}
void WorkbenchSettings::setOverlayOpacity(double opacity) { store(kOverlayOpacity, std::clamp(opacity, 0.0, 1.0)); }

QByteArray WorkbenchSettings::windowGeometry() const { return m_settings->value(kWindowGeometry).toByteArray(); }
void WorkbenchSettings::setWindowGeometry(const QByteArray& g) { store(kWindowGeometry, g); }
QByteArray WorkbenchSettings::windowState() const { return m_settings->value(kWindowState).toByteArray(); }
void WorkbenchSettings::setWindowState(const QByteArray& s) { store(kWindowState, s); }

QStringList WorkbenchSettings::recentDrives() const {
  QStringList list = m_settings->value(kRecentDrives).toStringList();
  list.removeDuplicates();
  while (list.size() > kMaxRecentDrives) list.removeLast();
  return list;
}

void WorkbenchSettings::addRecentDrive(const QString& dir) {
  const QString clean = QDir::cleanPath(QDir(dir).absolutePath());
  QStringList list = recentDrives();
  list.removeAll(clean);
  list.prepend(clean);
  while (list.size() > kMaxRecentDrives) list.removeLast();
  store(kRecentDrives, list);
}

void WorkbenchSettings::removeRecentDrive(const QString& dir) {
  QStringList list = recentDrives();
  list.removeAll(QDir::cleanPath(QDir(dir).absolutePath()));
  store(kRecentDrives, list);
}

void WorkbenchSettings::sync() { m_settings->sync(); }

}  // namespace digihead
