#include "dialogs/label_interop_dialog.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QToolButton>
#include <QVBoxLayout>

namespace digihead {

namespace {

// A line edit with a "…" button that picks a folder (or a file).
QWidget* pathRow(QWidget* parent, QLineEdit* edit, bool file) {
  auto* row = new QWidget(parent);
  auto* layout = new QHBoxLayout(row);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(edit);
  auto* browse = new QToolButton(row);
  browse->setText(QStringLiteral("…"));
  layout->addWidget(browse);
  QObject::connect(browse, &QToolButton::clicked, row, [row, edit, file] {
    const QString chosen = file ? QFileDialog::getOpenFileName(row, QString(), edit->text())
                                : QFileDialog::getExistingDirectory(row, QString(), edit->text());
    if (!chosen.isEmpty()) edit->setText(chosen);
  });
  return row;
}

QDialogButtonBox* okCancel(QDialog* d) {
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, d);
  QObject::connect(buttons, &QDialogButtonBox::accepted, d, &QDialog::accept);
  QObject::connect(buttons, &QDialogButtonBox::rejected, d, &QDialog::reject);
  return buttons;
}

std::filesystem::path toPath(const QString& s) { return std::filesystem::path(s.toStdString()); }

}  // namespace

LabelExportDialog::LabelExportDialog(QWidget* parent) : QDialog(parent) {
  setWindowTitle(tr("Export Labels"));
  setObjectName("labelExportDialog");
  m_format = new QComboBox(this);
  m_format->setObjectName("exportFormat");
  for (const char* f : {"coco", "cvat", "voc", "cityscapes", "labelme"}) m_format->addItem(QString::fromLatin1(f));
  m_source = new QComboBox(this);
  m_source->setObjectName("exportSource");
  m_source->addItem(tr("Hand annotations"), "hand");
  m_source->addItem(tr("Auto-annotations"), "auto");
  m_source->addItem(tr("Both"), "both");
  m_auto = new QLineEdit(this);
  m_auto->setObjectName("exportAutoFolder");
  m_auto->setPlaceholderText(tr("the --out folder of annotate"));
  m_out = new QLineEdit(this);
  m_out->setObjectName("exportOutFolder");
  m_tolerance = new QDoubleSpinBox(this);
  m_tolerance->setObjectName("exportTolerance");
  m_tolerance->setRange(0, 50);
  m_tolerance->setValue(1.0);
  m_tolerance->setSuffix(tr(" px"));
  m_overwrite = new QCheckBox(tr("Replace files an earlier export left"), this);
  m_overwrite->setObjectName("exportOverwrite");
  auto* form = new QFormLayout;
  form->addRow(tr("Format"), m_format);
  form->addRow(tr("Masks"), m_source);
  form->addRow(tr("Auto-annotations"), pathRow(this, m_auto, false));
  form->addRow(tr("Output folder"), pathRow(this, m_out, false));
  form->addRow(tr("labelme tolerance"), m_tolerance);
  form->addRow(QString(), m_overwrite);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(form);
  layout->addWidget(okCancel(this));
  auto update = [this] {
    m_auto->setEnabled(m_source->currentData().toString() != "hand");
    m_tolerance->setEnabled(m_format->currentText() == "labelme");
  };
  connect(m_source, &QComboBox::currentIndexChanged, this, update);
  connect(m_format, &QComboBox::currentIndexChanged, this, update);
  update();
}

void LabelExportDialog::setDrive(const QString& dir) {
  m_drive = dir;
  if (m_out->text().isEmpty()) {
    const QFileInfo info(QDir::cleanPath(dir));
    m_out->setText(info.dir().filePath(info.fileName() + "-labels"));
  }
}

LabelExportParams LabelExportDialog::params() const {
  LabelExportParams p;
  p.drive = toPath(m_drive);
  p.format = labelFormatFromName(m_format->currentText().toStdString());
  const QString source = m_source->currentData().toString();
  p.source = source == "hand" ? LabelSource::Hand : source == "auto" ? LabelSource::Auto : LabelSource::Both;
  p.autoDir = toPath(m_auto->text());
  p.out = toPath(m_out->text());
  p.tolerance = m_tolerance->value();
  p.overwrite = m_overwrite->isChecked();
  return p;
}

LabelImportDialog::LabelImportDialog(QWidget* parent) : QDialog(parent) {
  setWindowTitle(tr("Import Labels"));
  setObjectName("labelImportDialog");
  m_format = new QComboBox(this);
  m_format->setObjectName("importFormat");
  for (const char* f : {"camvid", "cityscapes", "cvat", "voc", "coco", "labelme"}) m_format->addItem(QString::fromLatin1(f));
  m_from = new QLineEdit(this);
  m_from->setObjectName("importFrom");
  m_from->setPlaceholderText(tr("a folder of label files (coco: the JSON file)"));
  m_map = new QLineEdit(this);
  m_map->setObjectName("importMap");
  m_map->setPlaceholderText(tr("optional: class = safe | unsafe | unannotated"));
  m_names = new QLineEdit(this);
  m_names->setObjectName("importNames");
  m_names->setPlaceholderText(tr("optional: CSV source,frame"));
  m_overwrite = new QCheckBox(tr("Replace masks that exist (hand-made ones too)"), this);
  m_overwrite->setObjectName("importOverwrite");
  auto* form = new QFormLayout;
  form->addRow(tr("Format"), m_format);
  form->addRow(tr("Labels"), pathRow(this, m_from, false));
  form->addRow(tr("Mapping file"), pathRow(this, m_map, true));
  form->addRow(tr("Frame names"), pathRow(this, m_names, true));
  form->addRow(QString(), m_overwrite);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(form);
  layout->addWidget(okCancel(this));
}

LabelImportParams LabelImportDialog::params() const {
  LabelImportParams p;
  p.format = labelFormatFromName(m_format->currentText().toStdString());
  p.from = toPath(m_from->text());
  p.drive = toPath(m_drive);
  p.mapping = toPath(m_map->text());
  p.names = toPath(m_names->text());
  p.overwrite = m_overwrite->isChecked();
  return p;
}

}  // namespace digihead
