#pragma once

#include <QDialog>

#include "interop/label_export.h"
#include "interop/label_import.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLineEdit;

namespace digihead {

/// File ▸ Export Labels…: the options of `digihead-cli export` for the open
/// drive (format, hand / auto / both, the auto-annotation folder, the output
/// folder, labelme's tolerance, overwrite). The main window runs the export
/// on its JobRunner when the dialog is accepted.
class LabelExportDialog : public QDialog {
  Q_OBJECT
 public:
  explicit LabelExportDialog(QWidget* parent = nullptr);
  /// The drive to export; the output folder defaults to DRIVE-labels beside it.
  void setDrive(const QString& dir);
  LabelExportParams params() const;

 private:
  QString m_drive;
  QComboBox* m_format;
  QComboBox* m_source;
  QLineEdit* m_auto;
  QLineEdit* m_out;
  QDoubleSpinBox* m_tolerance;
  QCheckBox* m_overwrite;
};

/// File ▸ Import Labels…: the options of `digihead-cli import-labels` into
/// the open drive (format, where the labels are, mapping and names files,
/// overwrite).
class LabelImportDialog : public QDialog {
  Q_OBJECT
 public:
  explicit LabelImportDialog(QWidget* parent = nullptr);
  void setDrive(const QString& dir) { m_drive = dir; }
  LabelImportParams params() const;

 private:
  QString m_drive;
  QComboBox* m_format;
  QLineEdit* m_from;
  QLineEdit* m_map;
  QLineEdit* m_names;
  QCheckBox* m_overwrite;
};

}  // namespace digihead
