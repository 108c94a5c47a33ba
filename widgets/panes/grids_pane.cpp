#include "panes/grids_pane.h"

#include <QComboBox>
#include <QEvent>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPointer>
#include <QPushButton>
#include <QScrollArea>
#include <QSlider>
#include <QSpinBox>
#include <QSplitter>
#include <QVBoxLayout>
#include <algorithm>

#include "eval/grid_training.h"
#include "jobs/job_runner.h"
#include "jobs/thread_priority.h"
#include "views/counted_text.h"
#include "views/frame_view.h"
#include "views/image_convert.h"
#include "views/label_overlay.h"

namespace digihead {

namespace {
constexpr int kThumbWidth = 140;
constexpr int kThumbsPerRow = 4;   // the widest the columns go
constexpr int kThumbSpacing = 6;

// `widget` after a label naming it, in a row of controls.
void addLabelled(QBoxLayout* row, const QString& label, QWidget* widget) {
  row->addWidget(new QLabel(label));
  row->addWidget(widget);
}
}

GridsPane::GridsPane(QWidget* parent) : QWidget(parent) {
  setObjectName("gridsPane");

  auto* buildA = new QPushButton(tr("Build from drive"));
  buildA->setObjectName("gridsBuild");
  buildA->setToolTip(tr("Build every class's grid from the open drive's annotations (background job)"));
  connect(buildA, &QPushButton::clicked, this, [this] { buildFromDrive(m_drive); });
  auto* openA = new QPushButton(tr("Open .pgrids…"));
  connect(openA, &QPushButton::clicked, this, [this] { openFile(false); });
  m_cell = new QSpinBox;
  m_cell->setObjectName("gridsCell");
  m_cell->setRange(1, 64);
  m_cell->setValue(5);
  m_cell->setSuffix(tr(" px"));
  m_cell->setToolTip(tr("Cell size: the grid's values are averaged over c×c pixels"));
  connect(m_cell, &QSpinBox::valueChanged, this, [this] {
    rebuildThumbnails();
    updateOverlay();
    updateComparison();
  });
  m_modeBox = new QComboBox;
  m_modeBox->setObjectName("gridsMode");
  m_modeBox->addItems({"thesis", "single", "shrink"});
  m_modeBox->setToolTip(tr("Thesis: each class's own frames; single: all frames pooled; shrink: toward the pool"));
  connect(m_modeBox, &QComboBox::currentTextChanged, this, [this](const QString& m) {
    m_mode = gridModeFromName(m.toStdString());
    if (m_a) m_a->setMode(m_mode, m_a->shrinkFrames());
    if (m_b) m_b->setMode(m_mode, m_b->shrinkFrames());
    rebuildThumbnails();
    updateOverlay();
    updateComparison();
  });
  m_masksBox = new QComboBox;
  m_masksBox->setObjectName("gridsMasks");
  m_masksBox->addItems({"annotations", "truth"});
  m_masksBox->setToolTip(tr("Masks the grids are built from: hand annotations, or truth (synthetic drives)"));
  m_info = new QLabel(tr("No grids yet: build them from the drive's annotations, or open a .pgrids file."));
  m_info->setObjectName("gridsInfo");
  m_info->setWordWrap(true);

  auto* bar = new QHBoxLayout;
  bar->addWidget(buildA);
  bar->addWidget(openA);
  addLabelled(bar, tr("Masks"), m_masksBox);
  addLabelled(bar, tr("Mode"), m_modeBox);
  addLabelled(bar, tr("Cell"), m_cell);
  bar->addStretch();

  m_thumbHost = new QWidget;
  m_thumbs = new QGridLayout(m_thumbHost);
  m_thumbs->setSpacing(kThumbSpacing);
  auto* scroll = m_thumbScroll = new QScrollArea;
  scroll->setObjectName("gridsThumbScroll");
  scroll->setWidget(m_thumbHost);
  scroll->setWidgetResizable(true);
  scroll->viewport()->installEventFilter(this);  // the columns follow its width

  m_overlay = new FrameView;
  m_overlay->setObjectName("gridsOverlay");
  m_opacity = new QSlider(Qt::Horizontal);
  m_opacity->setObjectName("gridsOpacity");
  m_opacity->setRange(0, 100);
  m_opacity->setValue(50);
  connect(m_opacity, &QSlider::valueChanged, this, [this] { updateOverlay(); });
  m_overlayInfo = new QLabel;
  m_overlayInfo->setWordWrap(true);
  auto* overlayBox = new QGroupBox(tr("Current frame with its class's grid"));
  auto* ov = new QVBoxLayout(overlayBox);
  ov->addWidget(m_overlay, 1);
  auto* opRow = new QHBoxLayout;
  addLabelled(opRow, tr("Opacity"), m_opacity);
  ov->addLayout(opRow);
  ov->addWidget(m_overlayInfo);

  m_compareView = new FrameView;
  m_compareView->setObjectName("gridsCompare");
  m_compareClass = new QComboBox;
  m_compareClass->setObjectName("gridsCompareClass");
  const MovementClassifier classifier;
  for (int i = 0; i < classifier.classCount(); ++i)
    m_compareClass->addItem(QString::fromStdString(classifier.name(classifier.fromIndex(i))), classifier.fromIndex(i));
  m_compareClass->setCurrentIndex(classifier.index(0));
  connect(m_compareClass, &QComboBox::currentIndexChanged, this, [this] { updateComparison(); });
  m_compareThreshold = new QDoubleSpinBox;
  m_compareThreshold->setObjectName("gridsCompareThreshold");
  m_compareThreshold->setRange(0.5, 0.99);
  m_compareThreshold->setSingleStep(0.01);
  m_compareThreshold->setValue(0.9);
  connect(m_compareThreshold, &QDoubleSpinBox::valueChanged, this, [this] { updateComparison(); });
  auto* buildB = new QPushButton(tr("Second drive…"));
  buildB->setObjectName("gridsBuildSecond");
  buildB->setToolTip(tr("Build the grids of another drive to compare with (background job)"));
  connect(buildB, &QPushButton::clicked, this, [this] {
    const QString dir = QFileDialog::getExistingDirectory(this, tr("Second drive"));
    if (!dir.isEmpty()) buildFromDrive(dir, true);
  });
  auto* openB = new QPushButton(tr("Open .pgrids…"));
  connect(openB, &QPushButton::clicked, this, [this] { openFile(true); });
  m_compareInfo = new QLabel(tr("Blue: safe in this drive only; aqua: in the second only; grey-blue: both; "
                                "purple: safe in one, unsafe in the other."));
  m_compareInfo->setObjectName("gridsCompareInfo");
  m_compareInfo->setWordWrap(true);
  // Two lines at the narrowest: a wrapped label's minimum is one line, so in a
  // squeezed splitter the comparison view was laid over its first line.
  m_compareInfo->setMinimumHeight(2 * m_compareInfo->fontMetrics().lineSpacing() + 2);
  m_compareView->setMinimumHeight(70);  // what the legend's second line takes, so the pane still fits 700 px
  auto* compareBox = new QGroupBox(tr("Two-drive comparison (Figures 53–54)"));
  auto* cv = new QVBoxLayout(compareBox);
  auto* cRow = new QHBoxLayout;
  cRow->addWidget(buildB);
  cRow->addWidget(openB);
  addLabelled(cRow, tr("Class"), m_compareClass);
  addLabelled(cRow, tr("Threshold"), m_compareThreshold);
  cv->addLayout(cRow);
  cv->addWidget(m_compareView, 1);
  cv->addWidget(m_compareInfo);

  auto* right = new QSplitter(Qt::Vertical);
  right->addWidget(overlayBox);
  right->addWidget(compareBox);
  auto* split = new QSplitter(Qt::Horizontal);
  split->addWidget(scroll);
  split->addWidget(right);
  split->setStretchFactor(0, 1);
  split->setStretchFactor(1, 1);
  // Room for three columns of thumbnails (four made the pane alone wider than
  // a 1024 px window); wider, they take as many columns as fit, up to four,
  // so none is cut at the splitter.
  scroll->setMinimumWidth((kThumbsPerRow - 1) * (kThumbWidth + 14) + 40);

  auto* top = new QVBoxLayout(this);
  top->setContentsMargins(4, 4, 4, 4);
  top->addLayout(bar);
  top->addWidget(m_info);
  top->addWidget(split, 1);
}

void GridsPane::setJobRunner(JobRunner* jobs) {
  if (m_jobs) m_jobs->removeLane(m_thumbLane);
  m_jobs = jobs;
  m_thumbLane = m_jobs ? m_jobs->addLane(QStringLiteral("grid thumbnails")) : 0;
}

GridsPane::~GridsPane() {
  if (m_jobs) {
    m_jobs->removeLane(m_thumbLane);
    if (m_jobA) m_jobs->cancel(m_jobA);
    if (m_jobB) m_jobs->cancel(m_jobB);
  }
}

void GridsPane::setDrive(const QString& dir) { m_drive = dir; }

void GridsPane::setSources(const SweepSources& s) {
  m_sources = s;
  m_masksBox->setCurrentText(QString::fromStdString(maskSourceName(s.trainMasks)));
}

int GridsPane::buildFromDrive(const QString& dir, bool second) {
  if (!m_jobs || dir.isEmpty()) return 0;
  int& id = second ? m_jobB : m_jobA;
  if (id) m_jobs->cancel(id);
  SweepSources src = m_sources;
  src.trainMasks = parseMaskSource(m_masksBox->currentText().toStdString());
  GridTrainingOptions options;
  options.mode = m_mode;
  options.cell = cellSize();
  const std::string path = dir.toStdString();
  auto out = std::make_shared<GridTrainingResult>();
  id = m_jobs->start(
      second ? tr("Building the second drive's grids") : tr("Building grids"),
      [path, src, options, out](const JobControl& job) {
        const Drive d = Drive::open(path);
        *out = trainPGridSet({sweepTrainDrive(d, src, job)}, options, job);
        return QVariant(static_cast<qulonglong>(out->framesUsed));
      },
      [this, self = QPointer<GridsPane>(this), second, out, dir](const JobResult& r) {
        if (!self) return;
        (second ? m_jobB : m_jobA) = 0;
        if (r.outcome == JobResult::Outcome::Failed) {
          m_info->setText(r.error);
          emit buildFailed(r.error);
          return;
        }
        if (r.outcome != JobResult::Outcome::Finished) return;
        setGrids(out->set, second);
        if (!second)
          m_info->setText(tr("Grids of %1: %2 annotated frames (%3 without a class left out).")
                              .arg(dir)
                              .arg(out->framesUsed)
                              .arg(out->framesWithoutClass));
      });
  return id;
}

void GridsPane::openFile(bool second) {
  const QString path = QFileDialog::getOpenFileName(this, tr("Open grid set"), {}, tr("Grid sets (*.pgrids);;All files (*)"));
  if (path.isEmpty()) return;
  try {
    setGrids(PGridSet::load(path.toStdString()), second);
  } catch (const std::exception& e) {
    m_info->setText(QString::fromLocal8Bit(e.what()));
    emit buildFailed(m_info->text());
  }
}

void GridsPane::setGrids(const PGridSet& set, bool second) {
  (second ? m_b : m_a) = set;
  if (!second) {
    rebuildThumbnails();
    updateOverlay();
  }
  updateComparison();
  emit gridsChanged();
}

void GridsPane::setCellSize(int px) { m_cell->setValue(px); }
int GridsPane::cellSize() const { return m_cell->value(); }
void GridsPane::setGridMode(GridMode m) { m_modeBox->setCurrentText(QString::fromStdString(gridModeName(m))); }
void GridsPane::setOverlayOpacity(double opacity) { m_opacity->setValue(static_cast<int>(std::lround(opacity * 100))); }

namespace {

QImage renderClassImage(const PGridSet& set, MovementClass c, int cell) {
  if (set.empty()) return {};
  const CellLayout layout{set.size(), cell};
  const cv::Mat values = cellValues(set.effectiveCells(c, cell), layout, GridWeights{});
  return toQImage(expandCells(renderValues(values), layout));
}

}  // namespace

QImage GridsPane::classImage(MovementClass c) const { return m_a ? renderClassImage(*m_a, c, cellSize()) : QImage(); }

std::uint32_t GridsPane::framesBehind(MovementClass c) const { return m_a ? m_a->grid(c).annotations() : 0; }

QString GridsPane::classCaption(MovementClass c) const {
  if (!m_a) return {};
  const MovementClassifier& k = m_a->classifier();
  QString text = tr("%1 · %2").arg(QString::fromStdString(k.name(c)), counted(framesBehind(c), tr("%1 frame"), tr("%1 frames")));
  if (m_a->mode() == GridMode::Thesis && framesBehind(c) == 0) {
    const std::optional<MovementClass> s = m_a->servingClass(c);
    text += s ? tr("\n(uses %1)").arg(QString::fromStdString(k.name(*s))) : tr("\n(no data)");
  }
  return text;
}

void GridsPane::rebuildThumbnails() {
  m_overlayGrids.clear();
  m_thumbsPending = false;
  if (m_jobs) m_jobs->cancelLane(m_thumbLane);  // a render of the previous set or cell size is never shown
  if (!m_a || m_a->empty() || !m_jobs) {
    for (QLabel* l : m_thumbLabels) delete l;
    m_thumbLabels.clear();
    return;
  }
  // The copy shares the grids' planes (cv::Mat), which nothing edits.
  m_thumbsPending = true;
  auto thumbs = std::make_shared<std::vector<QImage>>();
  m_jobs->startLatest(
      m_thumbLane,
      [set = *m_a, cell = cellSize(), thumbs](const JobControl& job) {
        lowerThisThreadsPriority(2);
        const MovementClassifier& k = set.classifier();
        for (int i = 0; i < k.classCount(); ++i) {
          if (job.stopRequested()) throw JobCancelled{};
          thumbs->push_back(renderClassImage(set, k.fromIndex(i), cell).scaledToWidth(kThumbWidth, Qt::FastTransformation));
        }
        return QVariant();
      },
      [this, thumbs](const JobResult& r) {
        if (r.outcome == JobResult::Outcome::Finished) showThumbnails(*thumbs);
        else m_thumbsPending = false;  // a failed render leaves the old thumbnails
      });
}

void GridsPane::showThumbnails(const std::vector<QImage>& thumbs) {
  if (!m_a) return;
  m_thumbsPending = false;
  for (QLabel* l : m_thumbLabels) delete l;
  m_thumbLabels.clear();
  const MovementClassifier& k = m_a->classifier();
  for (int i = 0; i < k.classCount() && i < static_cast<int>(thumbs.size()); ++i) {
    const MovementClass c = k.fromIndex(i);
    auto* image = new QLabel(m_thumbHost);
    image->setObjectName(QStringLiteral("gridsThumb%1").arg(QString::fromStdString(k.name(c))));
    image->setPixmap(QPixmap::fromImage(thumbs[static_cast<std::size_t>(i)]));
    auto* caption = new QLabel(classCaption(c), m_thumbHost);
    caption->setAlignment(Qt::AlignCenter);
    m_thumbLabels.push_back(image);
    m_thumbLabels.push_back(caption);
  }
  m_thumbColumns = 0;
  layOutThumbnails();
}

int GridsPane::thumbColumnsThatFit() const {
  const QMargins m = m_thumbs->contentsMargins();
  const int room = m_thumbScroll->viewport()->width() - m.left() - m.right() + kThumbSpacing;
  return std::clamp(room / (kThumbWidth + kThumbSpacing), 1, kThumbsPerRow);
}

void GridsPane::layOutThumbnails() {
  const int columns = thumbColumnsThatFit();
  if (columns == m_thumbColumns) return;
  m_thumbColumns = columns;
  for (QLabel* l : m_thumbLabels) m_thumbs->removeWidget(l);
  for (std::size_t j = 0; j + 1 < m_thumbLabels.size(); j += 2) {
    const int i = static_cast<int>(j / 2);
    m_thumbs->addWidget(m_thumbLabels[j], 2 * (i / columns), i % columns, Qt::AlignCenter);
    m_thumbs->addWidget(m_thumbLabels[j + 1], 2 * (i / columns) + 1, i % columns, Qt::AlignCenter);
  }
}

bool GridsPane::eventFilter(QObject* watched, QEvent* e) {
  if (watched == m_thumbScroll->viewport() && e->type() == QEvent::Resize) layOutThumbnails();
  return QWidget::eventFilter(watched, e);
}

void GridsPane::setCurrentFrame(int frame, const QImage& image, std::optional<double> shiftX) {
  m_frame = frame;
  m_frameImage = image;
  m_shift = shiftX;
  updateOverlay();
}

void GridsPane::updateOverlay() {
  if (m_frameImage.isNull()) {
    m_overlay->setImage({});
    return;
  }
  if (!m_a || m_a->empty() || m_a->size() != cv::Size(m_frameImage.width(), m_frameImage.height())) {
    m_overlay->setImage(m_frameImage);
    m_overlayInfo->setText(m_a ? tr("The grids are not the size of this drive's frames.") : tr("Frame %1").arg(m_frame));
    return;
  }
  const MovementClassifier& k = m_a->classifier();
  const MovementClass c = k.classify(m_shift.value_or(0.0), m_frameImage.width());
  // Each step shows a frame: its class's rendering is kept until the grids, cell size or mode change.
  auto it = m_overlayGrids.find(c);
  if (it == m_overlayGrids.end()) {
    const CellLayout layout{m_a->size(), cellSize()};
    const cv::Mat values = cellValues(m_a->effectiveCells(c, cellSize()), layout, GridWeights{});
    it = m_overlayGrids.emplace(c, expandCells(renderValues(values), layout)).first;
  }
  m_overlay->setImage(imageOverlay(m_frameImage, it->second, m_opacity->value() / 100.0));
  m_overlayInfo->setText(tr("Frame %1, class %2%3").arg(m_frame).arg(classCaption(c)).arg(m_shift ? QString() : tr(" — no movement estimate: Center")));
}

void GridsPane::setComparisonClass(MovementClass c) {
  const int i = m_compareClass->findData(c);
  if (i >= 0) m_compareClass->setCurrentIndex(i);
}

void GridsPane::setComparisonThreshold(double t) { m_compareThreshold->setValue(t); }

void GridsPane::updateComparison() {
  m_comparison.reset();
  if (!m_a || !m_b || m_a->empty() || m_b->empty()) {
    m_compareView->setImage({});
    return;
  }
  try {
    m_comparison = compareGrids(*m_a, *m_b, m_compareClass->currentData().toInt(), cellSize(), m_compareThreshold->value());
  } catch (const std::exception& e) {
    m_compareInfo->setText(QString::fromLocal8Bit(e.what()));
    m_compareView->setImage({});
    return;
  }
  m_compareView->setImage(toQImage(m_comparison->image));
  m_compareInfo->setText(tr("%1: %2% of the lower half classified differently, %3% safe in one and unsafe in the other. "
                            "Blue: safe here only; aqua: in the second drive only; grey-blue: both; purple: conflict.")
                             .arg(m_compareClass->currentText())
                             .arg(100 * m_comparison->differ, 0, 'f', 1)
                             .arg(100 * m_comparison->conflict, 0, 'f', 1));
}

}  // namespace digihead
