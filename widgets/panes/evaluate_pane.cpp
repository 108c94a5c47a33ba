#include "panes/evaluate_pane.h"

#include <QChart>
#include <QChartView>
#include <QComboBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLegend>
#include <QLineSeries>
#include <QMessageBox>
#include <QPainter>
#include <QPointer>
#include <QPushButton>
#include <QSaveFile>
#include <QScrollArea>
#include <QScrollBar>
#include <QSlider>
#include <QSpinBox>
#include <QSplitter>
#include <QSvgGenerator>
#include <QTabWidget>
#include <QTableWidget>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>
#include <QValueAxis>
#include <cmath>
#include <iterator>
#include <tuple>
#include <utility>

#include "common/error.h"
#include "drive/output_guard.h"
#include "jobs/job_runner.h"
#include "movement/calibrated_drive_movement.h"
#include "movement/movement_evaluation.h"
#include "views/counted_text.h"
#include "views/frame_view.h"
#include "views/label_overlay.h"

namespace digihead {

namespace {

std::vector<double> steps(int from, int to, int by, double scale) {
  std::vector<double> v;
  for (int i = from; i <= to; i += by) v.push_back(i / scale);
  return v;
}

std::int64_t millionths(double x) { return std::llround(x * 1e6); }

QString percent(const SweepStat& s) {
  if (s.n == 0 || std::isnan(s.mean)) return QStringLiteral("n/a");
  QString t = QStringLiteral("%1%").arg(100 * s.mean, 0, 'f', 2);
  if (s.n > 1) t += QStringLiteral(" ± %1").arg(100 * s.std, 0, 'f', 2);
  return t;
}

QStringList toQStringList(const std::vector<std::string>& names) {
  QStringList list;
  for (const std::string& n : names) list << QString::fromStdString(n);
  return list;
}

QComboBox* sourceBox(const QStringList& items, const QString& current, const QString& name) {
  auto* b = new QComboBox;
  b->setObjectName(name);
  b->addItems(items);
  b->setCurrentText(current);
  return b;
}

/// A chart of accuracy and completeness (%) against x, with a marker line at the chosen point.
QChartView* makeChart(const QString& title, const QString& xTitle, double xMin, double xMax, QLineSeries*& acc,
                      QLineSeries*& comp, QLineSeries*& marker) {
  auto* chart = new QChart;
  chart->setTitle(title);
  acc = new QLineSeries;
  acc->setName(QObject::tr("accuracy"));
  acc->setColor(QColor(0, 80, 255));
  comp = new QLineSeries;
  comp->setName(QObject::tr("completeness"));
  comp->setColor(QColor(235, 20, 20));
  marker = new QLineSeries;
  marker->setName(QObject::tr("chosen"));
  marker->setColor(QColor(120, 120, 120));
  for (QLineSeries* s : {acc, comp, marker}) chart->addSeries(s);
  auto* x = new QValueAxis;
  x->setRange(xMin, xMax);
  x->setTitleText(xTitle);
  x->setLabelFormat("%.2f");
  auto* y = new QValueAxis;
  // Padded beyond 0–100 so a line at 100 % (or 0 %) is drawn inside the
  // plot, not on its border; the ticks stay at 0, 20, … 100.
  y->setRange(-4, 104);
  y->setTickType(QValueAxis::TicksDynamic);
  y->setTickAnchor(0);
  y->setTickInterval(20);
  y->setTitleText(QObject::tr("%"));
  y->setLabelFormat("%.0f");
  chart->addAxis(x, Qt::AlignBottom);
  chart->addAxis(y, Qt::AlignLeft);
  for (QLineSeries* s : {acc, comp, marker}) {
    s->attachAxis(x);
    s->attachAxis(y);
  }
  chart->legend()->setAlignment(Qt::AlignBottom);
  chart->setMargins(QMargins(4, 4, 4, 4));
  auto* view = new QChartView(chart);
  view->setRenderHint(QPainter::Antialiasing);
  view->setMinimumSize(260, 200);  // two side by side still leave the controls their width at 1024 px
  return view;
}

// A slider over [from, to] hundredths and a spin box showing the same fraction,
// named `name` + "Slider" and `name` + "Spin".
std::pair<QSlider*, QDoubleSpinBox*> fractionControls(const QString& name, int from, int to, int value) {
  auto* slider = new QSlider(Qt::Horizontal);
  slider->setObjectName(name + "Slider");
  slider->setRange(from, to);
  slider->setValue(value);
  auto* spin = new QDoubleSpinBox;
  spin->setObjectName(name + "Spin");
  spin->setRange(from / 100.0, to / 100.0);
  spin->setSingleStep(0.01);
  spin->setDecimals(2);
  spin->setValue(value / 100.0);
  return {slider, spin};
}

}  // namespace

QColor EvaluatePane::scoreColor(double v) {
  // Fixed anchors, not the table's own lowest and highest: scaled to its
  // range, a table of 99.2–99.9 % painted 99.61 % red. Half the cells right
  // (a coin) is red, 80 % yellow, 95 % and above green, linear in between,
  // so a colour means the same in every table, drive and sweep.
  constexpr double kRed = 0.5, kYellow = 0.8, kGreen = 0.95;
  const double t = v <= kYellow ? 0.5 * std::clamp((v - kRed) / (kYellow - kRed), 0.0, 1.0)
                                : 0.5 + 0.5 * std::clamp((v - kYellow) / (kGreen - kYellow), 0.0, 1.0);
  return QColor::fromHsvF(static_cast<float>(t / 3.0), 0.55f, 1.0f);  // hue 0 (red) … 1/3 (green)
}

const std::vector<double>& EvaluatePane::tableThresholds() {
  static const std::vector<double> v{0.5, 0.6, 0.7, 0.8, 0.9, 0.98};
  return v;
}
const std::vector<double>& EvaluatePane::tableSubsamples() {
  static const std::vector<double> v{0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7};
  return v;
}
const std::vector<double>& EvaluatePane::chartSubsamples() {
  static const std::vector<double> v{0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
  return v;
}
const std::vector<double>& EvaluatePane::chartThresholds() {
  static const std::vector<double> v = steps(50, 99, 1, 100.0);
  return v;
}

EvaluatePane::EvaluatePane(QWidget* parent) : QWidget(parent) {
  setObjectName("evaluatePane");
  m_deferred = new QTimer(this);
  m_deferred->setSingleShot(true);
  m_deferred->setInterval(0);
  connect(m_deferred, &QTimer::timeout, this, &EvaluatePane::updateDeferred);
  m_options.modes = {GridMode::Thesis};
  m_options.repeats = 5;

  QGroupBox* drives = buildDrivesBox();
  QGroupBox* point = buildPointBox();
  buildCharts();
  QTabWidget* tables = buildTables();
  QHBoxLayout* buttons = buildExportButtons();
  m_preview = new FrameView;
  m_preview->setObjectName("evalPreview");
  m_previewInfo = new QLabel(tr("The current frame, auto-annotated at the chosen point"));
  m_previewInfo->setObjectName("evalPreviewInfo");
  m_previewInfo->setWordWrap(true);

  layOut(drives, point, tables, buttons);
}

namespace {

/// A scroll area's content that asks for no more than its minimum: the area
/// then fits it to the viewport (the preview, which stretches, takes what is
/// left) and scrolls only below the minimum. With the preview's 640×480 hint
/// the column scrolled even at 1600×1000, the preview's lower part and caption
/// out of sight.
class FitToViewport : public QWidget {
 public:
  QSize sizeHint() const override { return minimumSizeHint(); }
  // The wrapped captions make the height depend on the width; QScrollArea then
  // sizes the content by heightForWidth(), which is the preferred height.
  int heightForWidth(int width) const override {
    return layout() ? layout()->totalMinimumHeightForWidth(width) : QWidget::heightForWidth(width);
  }
};

}  // namespace

void EvaluatePane::layOut(QGroupBox* drives, QGroupBox* point, QTabWidget* tables, QHBoxLayout* buttons) {
  auto* left = new FitToViewport;
  auto* lv = new QVBoxLayout(left);
  lv->setContentsMargins(0, 0, 0, 0);
  lv->addWidget(drives);
  lv->addWidget(point);
  lv->addWidget(m_preview, 1);
  lv->addWidget(m_previewInfo);
  auto* right = new QWidget;
  auto* rv = new QVBoxLayout(right);
  rv->setContentsMargins(0, 0, 0, 0);
  auto* charts = new QHBoxLayout;
  charts->addWidget(m_thresholdChartView);
  charts->addWidget(m_subsampleChartView);
  rv->addLayout(charts, 3);
  rv->addWidget(tables, 2);
  rv->addLayout(buttons);
  // The controls scroll rather than shrink: on a short window (1024×700 with
  // the accelerometer open) the layout would squeeze them below their minimum
  // size, down to nothing. The scroll area is never narrower than they need.
  auto* leftScroll = new QScrollArea;
  leftScroll->setObjectName("evalControlsScroll");
  leftScroll->setWidget(left);
  leftScroll->setWidgetResizable(true);
  leftScroll->setFrameShape(QFrame::NoFrame);
  leftScroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  leftScroll->setMinimumWidth(left->minimumSizeHint().width() + leftScroll->verticalScrollBar()->sizeHint().width());
  auto* split = new QSplitter(Qt::Horizontal);
  split->addWidget(leftScroll);
  split->addWidget(right);
  split->setStretchFactor(0, 2);
  split->setStretchFactor(1, 3);
  auto* top = new QVBoxLayout(this);
  top->setContentsMargins(4, 4, 4, 4);
  top->addWidget(split);
}

QGroupBox* EvaluatePane::buildDrivesBox() {
  m_train = new QComboBox;
  m_train->setObjectName("evalTrainDrive");
  m_test = new QComboBox;
  m_test->setObjectName("evalTestDrive");
  for (QComboBox* b : {m_train, m_test}) {
    b->setEditable(true);
    b->setMinimumContentsLength(28);
    b->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  }
  auto pick = [this](QComboBox* b) {
    auto* row = new QHBoxLayout;
    auto* browseButton = new QToolButton;
    browseButton->setText(tr("…"));
    browseButton->setToolTip(tr("Choose a drive folder"));
    connect(browseButton, &QToolButton::clicked, this, [this, b] { browse(b); });
    row->addWidget(b, 1);
    row->addWidget(browseButton);
    return row;
  };
  const SweepSources defaults;
  const QStringList masks{"annotations", "truth"}, classes = toQStringList(classSourceNames());
  m_trainMasks = sourceBox(masks, QString::fromStdString(maskSourceName(defaults.trainMasks)), "evalTrainMasks");
  m_trainClasses = sourceBox(classes, QString::fromStdString(classSourceName(defaults.trainClasses)), "evalTrainClasses");
  m_gold = sourceBox(masks, QString::fromStdString(maskSourceName(defaults.gold)), "evalGold");
  m_testFrames = sourceBox({"annotated", "all"}, QString::fromStdString(testFramesName(defaults.testFrames)), "evalTestFrames");
  m_testClasses = sourceBox(classes, QString::fromStdString(classSourceName(defaults.testClasses)), "evalTestClasses");
  m_trainMasks->setToolTip(tr("Masks that build the grids: hand annotations, or the truth of every frame (synthetic drives)"));
  m_trainClasses->setToolTip(tr("Class of a training frame without a hand dot: a detector, or the truth"));
  m_gold->setToolTip(tr("Gold masks the automatic annotation is scored against"));
  m_testFrames->setToolTip(tr("Frames scored: the hand-annotated ones, or every frame with a gold mask"));
  m_testClasses->setToolTip(tr("Class of a test frame: a detector (as in use), the hand dots, or the truth"));
  m_repeats = new QSpinBox;
  m_repeats->setObjectName("evalRepeats");
  m_repeats->setRange(1, 20);
  m_repeats->setValue(m_options.repeats);
  m_repeats->setToolTip(tr("Random sub-sample draws averaged per point"));
  m_cell = new QSpinBox;
  m_cell->setObjectName("evalCell");
  m_cell->setRange(1, 64);
  m_cell->setValue(m_options.cell);
  m_cell->setSuffix(tr(" px"));
  m_loadButton = new QPushButton(tr("Load"));
  m_loadButton->setObjectName("evalLoad");
  m_loadButton->setToolTip(tr("Read the masks of both drives (background job), then run the table sweep"));
  connect(m_loadButton, &QPushButton::clicked, this, [this] { load(); });
  m_dataInfo = new QLabel(tr("Choose a train and a test drive (the same one or two), then Load."));
  m_dataInfo->setObjectName("evalDataInfo");
  m_dataInfo->setWordWrap(true);

  auto* drives = new QGroupBox(tr("Drives"));
  auto* form = new QFormLayout(drives);
  form->addRow(tr("Train"), pick(m_train));
  form->addRow(tr("Test"), pick(m_test));
  auto* srcRow = new QGridLayout;
  // Labelled controls two to a row, in reading order.
  const std::pair<QString, QWidget*> sources[] = {
      {tr("Train masks"), m_trainMasks},   {tr("Train classes"), m_trainClasses},
      {tr("Gold"), m_gold},                {tr("Test frames"), m_testFrames},
      {tr("Test classes"), m_testClasses}, {tr("Cell"), m_cell},
      {tr("Draws"), m_repeats}};
  for (int i = 0; i < static_cast<int>(std::size(sources)); ++i) {
    srcRow->addWidget(new QLabel(sources[i].first), i / 2, 2 * (i % 2));
    srcRow->addWidget(sources[i].second, i / 2, 2 * (i % 2) + 1);
  }
  srcRow->addWidget(m_loadButton, 3, 3);
  form->addRow(srcRow);
  form->addRow(m_dataInfo);
  return drives;
}

QGroupBox* EvaluatePane::buildPointBox() {
  std::tie(m_thresholdSlider, m_thresholdSpin) = fractionControls("evalThreshold", 50, 99, 90);
  std::tie(m_subsampleSlider, m_subsampleSpin) = fractionControls("evalSubsample", 5, 100, 10);
  auto link = [this](QSlider* s, QDoubleSpinBox* b) {
    connect(s, &QSlider::valueChanged, this, [this, b](int v) {
      // Leave the spin box alone when it already says this (the user may be typing in it).
      if (std::lround(b->value() * 100) != v) {
        const QSignalBlocker block(b);
        b->setValue(v / 100.0);
      }
      updatePoint();
    });
    connect(b, &QDoubleSpinBox::valueChanged, s, [s](double v) { s->setValue(static_cast<int>(std::lround(v * 100))); });
  };
  link(m_thresholdSlider, m_thresholdSpin);
  link(m_subsampleSlider, m_subsampleSpin);
  m_accuracy = new QLabel(QStringLiteral("—"));
  m_accuracy->setObjectName("evalAccuracy");
  m_completeness = new QLabel(QStringLiteral("—"));
  m_completeness->setObjectName("evalCompleteness");
  for (QLabel* l : {m_accuracy, m_completeness}) {
    QFont f = l->font();
    f.setPointSizeF(f.pointSizeF() * 1.6);
    f.setBold(true);
    l->setFont(f);
  }
  auto* point = new QGroupBox(tr("Point"));
  auto* pg = new QGridLayout(point);
  pg->addWidget(new QLabel(tr("Threshold")), 0, 0);
  pg->addWidget(m_thresholdSlider, 0, 1);
  pg->addWidget(m_thresholdSpin, 0, 2);
  pg->addWidget(new QLabel(tr("Sub-sample")), 1, 0);
  pg->addWidget(m_subsampleSlider, 1, 1);
  pg->addWidget(m_subsampleSpin, 1, 2);
  pg->addWidget(new QLabel(tr("Accuracy")), 2, 0);
  pg->addWidget(m_accuracy, 2, 1, 1, 2);
  pg->addWidget(new QLabel(tr("Completeness")), 3, 0);
  pg->addWidget(m_completeness, 3, 1, 1, 2);
  return point;
}

// Short enough for a chart a third of a 1024 px window wide: the axis names
// the swept parameter, the title the value the other one is held at.
QString EvaluatePane::thresholdChartTitle(std::optional<double> subsample) {
  return subsample ? tr("At sub-sample rate %1").arg(*subsample, 0, 'f', 2) : tr("Against the threshold");
}

QString EvaluatePane::subsampleChartTitle(std::optional<double> threshold) {
  return threshold ? tr("At threshold %1").arg(*threshold, 0, 'f', 2) : tr("Against the sub-sample rate");
}

void EvaluatePane::buildCharts() {
  // Figures 48–50.
  m_thresholdChartView =
      makeChart(thresholdChartTitle(std::nullopt), tr("threshold"), 0.5, 0.99, m_tAcc, m_tComp, m_tMarker);
  m_thresholdChartView->setObjectName("evalThresholdChart");
  m_thresholdChart = m_thresholdChartView->chart();
  m_subsampleChartView =
      makeChart(subsampleChartTitle(std::nullopt), tr("sub-sample rate"), 0.0, 1.0, m_sAcc, m_sComp, m_sMarker);
  m_subsampleChartView->setObjectName("evalSubsampleChart");
  m_subsampleChart = m_subsampleChartView->chart();
}

QTabWidget* EvaluatePane::buildTables() {
  // Figures 44, 46 and 29.
  auto makeTable = [](const QString& name) {
    auto* t = new QTableWidget(static_cast<int>(tableSubsamples().size()), static_cast<int>(tableThresholds().size()));
    t->setObjectName(name);
    QStringList cols, rows;
    for (double v : tableThresholds()) cols << QString::number(v);
    for (double v : tableSubsamples()) rows << QString::number(v);
    t->setHorizontalHeaderLabels(cols);
    t->setVerticalHeaderLabels(rows);
    t->setEditTriggers(QAbstractItemView::NoEditTriggers);
    t->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    t->verticalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    t->setToolTip(QObject::tr("Rows: sub-sample rate; columns: threshold (mean over the draws)"));
    return t;
  };
  m_accuracyTable = makeTable("evalAccuracyTable");
  m_completenessTable = makeTable("evalCompletenessTable");
  m_movementTable = new QTableWidget(0, 6);
  m_movementTable->setObjectName("evalMovementTable");
  m_movementTable->setHorizontalHeaderLabels(
      {tr("drive"), tr("method"), tr("frames"), tr("error (±1 class)"), tr("error (exact)"), tr("mean error (px)")});
  m_movementTable->setEditTriggers(QAbstractItemView::NoEditTriggers);
  m_movementTable->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  m_movementTable->setToolTip(tr("Movement detectors against the gold dots (thesis 4.7, Figure 29)"));
  auto* movementBox = new QWidget;
  auto* mv = new QVBoxLayout(movementBox);
  mv->setContentsMargins(0, 0, 0, 0);
  auto* scoreButton = new QPushButton(tr("Score movement detectors"));
  scoreButton->setObjectName("evalScoreMovement");
  connect(scoreButton, &QPushButton::clicked, this, [this] { scoreMovement(); });
  mv->addWidget(scoreButton, 0, Qt::AlignLeft);
  mv->addWidget(m_movementTable);
  auto* tables = new QTabWidget;
  tables->addTab(m_accuracyTable, tr("Accuracy (Fig. 44)"));
  tables->addTab(m_completenessTable, tr("Completeness (Fig. 46)"));
  tables->addTab(movementBox, tr("Movement errors (Fig. 29)"));
  return tables;
}

QHBoxLayout* EvaluatePane::buildExportButtons() {
  auto* exportCsv = new QPushButton(tr("Export tables (CSV)…"));
  exportCsv->setObjectName("evalExportCsv");
  connect(exportCsv, &QPushButton::clicked, this, [this] {
    const QString path = QFileDialog::getSaveFileName(this, tr("Export tables"), "sweep_tables.csv", tr("CSV (*.csv)"));
    if (path.isEmpty() || warnIfRefused(path)) return;
    exportTablesCsv(path);
  });
  auto* exportCharts = new QPushButton(tr("Export charts (PNG/SVG)…"));
  exportCharts->setObjectName("evalExportCharts");
  connect(exportCharts, &QPushButton::clicked, this, [this] {
    const QString path = QFileDialog::getSaveFileName(this, tr("Export charts"), "sweep_threshold.png",
                                                      tr("PNG (*.png);;SVG (*.svg)"));
    if (path.isEmpty() || warnIfRefused(path)) return;
    const QFileInfo info(path);
    const QString other = info.dir().filePath(info.completeBaseName() + "_subsample." + info.suffix());
    exportChart(m_thresholdChartView, path);
    exportChart(m_subsampleChartView, other);
  });

  auto* buttons = new QHBoxLayout;
  buttons->addStretch();
  buttons->addWidget(exportCsv);
  buttons->addWidget(exportCharts);
  return buttons;
}

void EvaluatePane::setJobRunner(JobRunner* jobs) {
  if (m_jobs) m_jobs->removeLane(m_drawLane);
  m_jobs = jobs;
  m_drawLane = m_jobs ? m_jobs->addLane(QStringLiteral("evaluation draws")) : 0;
  m_drawingRate = -1;
  m_pendingRate.reset();
}

EvaluatePane::~EvaluatePane() {
  if (m_jobs) {
    m_jobs->removeLane(m_drawLane);
    if (m_loadJob) m_jobs->cancel(m_loadJob);
    if (m_tableJob) m_jobs->cancel(m_tableJob);
    if (m_movementJob) m_jobs->cancel(m_movementJob);
  }
}

void EvaluatePane::addDriveChoice(const QString& dir) {
  if (dir.isEmpty()) return;
  for (QComboBox* b : {m_train, m_test}) {
    if (b->findText(dir) < 0) b->addItem(dir);
    if (b->currentText().isEmpty()) b->setCurrentText(dir);
  }
}

void EvaluatePane::setTrainDrive(const QString& dir) { m_train->setCurrentText(dir); }
void EvaluatePane::setTestDrive(const QString& dir) { m_test->setCurrentText(dir); }
QString EvaluatePane::trainDrive() const { return m_train->currentText(); }
QString EvaluatePane::testDrive() const { return m_test->currentText(); }

void EvaluatePane::setSources(const SweepSources& s) {
  m_trainMasks->setCurrentText(QString::fromStdString(maskSourceName(s.trainMasks)));
  m_trainClasses->setCurrentText(QString::fromStdString(classSourceName(s.trainClasses)));
  m_gold->setCurrentText(QString::fromStdString(maskSourceName(s.gold)));
  m_testFrames->setCurrentText(QString::fromStdString(testFramesName(s.testFrames)));
  m_testClasses->setCurrentText(QString::fromStdString(classSourceName(s.testClasses)));
}

SweepSources EvaluatePane::sources() const {
  SweepSources s;
  // The boxes hold only names these parse (classSourceNames() and the like).
  s.trainMasks = parseMaskSource(m_trainMasks->currentText().toStdString());
  s.trainClasses = parseClassSource(m_trainClasses->currentText().toStdString());
  s.gold = parseMaskSource(m_gold->currentText().toStdString());
  s.testFrames = parseTestFrames(m_testFrames->currentText().toStdString());
  s.testClasses = parseClassSource(m_testClasses->currentText().toStdString());
  return s;
}

void EvaluatePane::setRepeats(int n) { m_repeats->setValue(n); }
void EvaluatePane::setCellSize(int px) { m_cell->setValue(px); }

double EvaluatePane::threshold() const { return m_thresholdSlider->value() / 100.0; }
double EvaluatePane::subsample() const { return m_subsampleSlider->value() / 100.0; }
QString EvaluatePane::accuracyText() const { return m_accuracy->text(); }
QString EvaluatePane::completenessText() const { return m_completeness->text(); }

void EvaluatePane::browse(QComboBox* box) {
  const QString dir = QFileDialog::getExistingDirectory(this, tr("Choose a drive"), box->currentText());
  if (dir.isEmpty()) return;
  if (box->findText(dir) < 0) box->addItem(dir);
  box->setCurrentText(dir);
}

int EvaluatePane::load() {
  if (!m_jobs || trainDrive().isEmpty() || testDrive().isEmpty()) return 0;
  if (m_loadJob) m_jobs->cancel(m_loadJob);
  if (m_tableJob) m_jobs->cancel(m_tableJob);
  const int generation = ++m_generation;
  SweepOptions options;
  options.cell = m_cell->value();
  options.repeats = m_repeats->value();
  options.modes = {GridMode::Thesis};
  const std::string train = trainDrive().toStdString(), test = testDrive().toStdString();
  const SweepSources src = sources();
  auto out = std::make_shared<std::shared_ptr<const SweepData>>();
  m_dataInfo->setText(tr("Loading…"));
  m_loadJob = m_jobs->start(
      tr("Loading masks for the sweep"),
      [train, test, src, options, out](const JobControl& job) {
        const Drive trainDrive = Drive::open(train);
        const Drive testDrive = train == test ? trainDrive : Drive::open(test);
        // Moved in: their per-frame shift maps are tens of MB on an hour-long drive.
        std::vector<SweepTrainDrive> t;
        t.push_back(sweepTrainDrive(trainDrive, src, job));
        std::vector<SweepTestDrive> s;
        s.push_back(sweepTestDrive(testDrive, src, job));
        *out = std::make_shared<const SweepData>(SweepData::load(t, s, options, job));
        return QVariant(static_cast<qulonglong>((*out)->trainFrames().size()));
      },
      [this, self = QPointer<EvaluatePane>(this), generation, options, out](const JobResult& r) {
        if (!self || generation != m_generation) return;
        m_loadJob = 0;
        if (r.outcome != JobResult::Outcome::Finished) {
          const QString msg = r.outcome == JobResult::Outcome::Cancelled ? tr("Loading cancelled.") : r.error;
          m_dataInfo->setText(msg);
          if (r.outcome == JobResult::Outcome::Failed) emit loadFailed(msg);
          return;
        }
        stopDrawing();
        m_curves.clear();
        m_points.reset();
        m_table.reset();
        m_chartRate = -2;
        m_options = options;
        m_data = *out;
        m_points = std::make_shared<SweepPointEvaluator>(*m_data, m_options);
        m_dataInfo->setText(
            tr("%1, %2%3 — cell %4 px, %5 per point.")
                .arg(counted(m_data->trainFrames().size(), tr("%1 training frame"), tr("%1 training frames")),
                     counted(m_data->testFrames().size(), tr("%1 test frame"), tr("%1 test frames")),
                     m_data->overlap() ? tr(" (the same frames: the thesis protocol)") : QString())
                .arg(m_options.cell)
                .arg(counted(m_options.repeats, tr("%1 draw"), tr("%1 draws"))));
        updatePoint();
        fillTables();
        emit loaded();
        startTableSweep();
      });
  return m_loadJob;
}

int EvaluatePane::scoreMovement() {
  if (!m_jobs || trainDrive().isEmpty() || testDrive().isEmpty()) return 0;
  if (m_movementJob) m_jobs->cancel(m_movementJob);
  std::vector<std::string> dirs{trainDrive().toStdString()};
  if (testDrive() != trainDrive()) dirs.push_back(testDrive().toStdString());
  const bool truth = m_gold->currentText() == "truth";
  const std::vector<std::string> methods{"thesis", "klt", "klt-cal"};
  const int workers = m_jobs->maxWorkers();
  auto out = std::make_shared<MovementEvaluation>();
  m_movementJob = m_jobs->start(
      tr("Scoring movement detectors"),
      [dirs, truth, methods, workers, out](const JobControl& job) {
        std::vector<DriveMethodEstimates> drives;
        for (const std::string& dir : dirs) {
          const Drive d = Drive::open(dir);
          DriveMethodEstimates e = driveMovementGold(d, truth ? GoldMovementSource::Truth : GoldMovementSource::Hand);
          std::vector<int> frames;
          for (const GoldMovement& g : e.gold) frames.push_back(g.frame);
          CalibratedMethodOptions calibrated;  // klt-cal: on the drive's own hand dots, dot frames cross-validated
          calibrated.detection.workers = workers;
          for (const std::string& m : methods) e.byMethod[m] = visualMethodEstimates(d, m, frames, calibrated, job);
          drives.push_back(std::move(e));
        }
        *out = evaluateMovement(drives, methods);
        return QVariant(static_cast<qulonglong>(out->results.size()));
      },
      [this, self = QPointer<EvaluatePane>(this), out](const JobResult& r) {
        if (!self) return;
        m_movementJob = 0;
        if (r.outcome == JobResult::Outcome::Failed) emit loadFailed(r.error);
        if (r.outcome != JobResult::Outcome::Finished) return;
        m_movementTable->setRowCount(static_cast<int>(out->results.size()));
        int row = 0;
        for (const MovementScore& sc : out->results) {
          const QStringList cells{QString::fromStdString(sc.drive), QString::fromStdString(sc.method), QString::number(sc.frames),
                                  QStringLiteral("%1%").arg(100 * sc.errorAdjacent, 0, 'f', 2),
                                  QStringLiteral("%1%").arg(100 * sc.errorExact, 0, 'f', 2),
                                  QString::number(sc.maePx, 'f', 2)};
          for (int c = 0; c < cells.size(); ++c) m_movementTable->setItem(row, c, new QTableWidgetItem(cells[c]));
          ++row;
        }
        emit movementScored();
      });
  return m_movementJob;
}

void EvaluatePane::startTableSweep() {
  SweepOptions options = m_options;
  options.thresholds = chartThresholds();
  options.subsamples = chartSubsamples();
  const std::shared_ptr<const SweepData> data = m_data;
  const int generation = m_generation;
  auto out = std::make_shared<SweepResult>();
  m_tableJob = m_jobs->start(
      tr("Sweep for the tables"),
      [data, options, out](const JobControl& job) {
        *out = runSweep(*data, options, job);
        return QVariant(static_cast<qulonglong>(out->points.size()));
      },
      [this, self = QPointer<EvaluatePane>(this), generation, out](const JobResult& r) {
        if (!self || generation != m_generation) return;
        m_tableJob = 0;
        if (r.outcome != JobResult::Outcome::Finished) return;
        m_table = std::move(*out);
        fillTables();
        updateSubsampleChart();
        emit tablesReady();
      });
}

void EvaluatePane::stopDrawing() {
  // The draws being made are of data going away: dropped (they hold the data until they end).
  m_pendingRate.reset();
  if (m_jobs) m_jobs->cancelLane(m_drawLane);
  m_drawingRate = -1;
}

void EvaluatePane::requestDraws(double rate) {
  if (!m_jobs || !m_points) return;
  if (m_drawingRate > 0) {
    if (std::lround(m_drawingRate * 1e6) != std::lround(rate * 1e6)) m_pendingRate = rate;
    return;
  }
  m_drawingRate = rate;
  auto out = std::make_shared<DrawResult>();
  // The curve against the threshold comes from the same draws: computed there too (250 evaluations).
  m_jobs->enqueue(
      m_drawLane,
      [points = m_points, data = m_data, rate, out](const JobControl&) {
        out->draws = points->computeDraws(rate);
        for (double t : chartThresholds()) {
          const SweepPointEvaluator::Point p = points->evaluate(out->draws, t);
          if (p.accuracy.n > 0) out->accuracy << QPointF(t, 100 * p.accuracy.mean);
          if (p.completeness.n > 0) out->completeness << QPointF(t, 100 * p.completeness.mean);
        }
        return QVariant();
      },
      [this, rate, out](const JobResult& r) { drawsArrived(rate, r.outcome == JobResult::Outcome::Finished ? out : nullptr); });
}

void EvaluatePane::drawsArrived(double rate, const std::shared_ptr<DrawResult>& result) {
  m_drawingRate = -1;
  if (m_points && result) {
    m_curves[millionths(rate)] = {std::move(result->accuracy), std::move(result->completeness)};
    m_points->addDraws(rate, std::move(result->draws));
  }
  if (m_pendingRate) {
    const double next = *m_pendingRate;
    m_pendingRate.reset();
    if (m_points && !m_points->hasDraws(next)) requestDraws(next);
  }
  updatePoint();
}

bool EvaluatePane::isUpToDate() const {
  return !m_points || (m_pointCurrent && !m_deferred->isActive() && m_drawingRate < 0);
}

void EvaluatePane::updatePoint() {
  if (!m_points) {
    m_accuracy->setText(QStringLiteral("—"));
    m_completeness->setText(QStringLiteral("—"));
    return;
  }
  QElapsedTimer timer;
  timer.start();
  if (!m_points->hasDraws(subsample())) {
    // New draws are summed off the GUI thread; the old numbers stay, greyed, until they arrive.
    m_pointCurrent = false;
    m_accuracy->setEnabled(false);
    m_completeness->setEnabled(false);
    requestDraws(subsample());
    m_lastUpdateMs = static_cast<double>(timer.nsecsElapsed()) / 1e6;
    return;
  }
  const SweepPointEvaluator::Point p = m_points->evaluate(subsample(), threshold());
  m_shownAccuracy = p.accuracy.mean;
  m_shownCompleteness = p.completeness.mean;
  m_accuracy->setText(percent(p.accuracy));
  m_completeness->setText(percent(p.completeness));
  m_accuracy->setEnabled(true);
  m_completeness->setEnabled(true);
  m_pointCurrent = true;
  m_tMarker->replace({QPointF(threshold(), 0), QPointF(threshold(), 100)});
  updateSubsampleChart();
  m_deferred->start();  // the curve and the preview, once the queued slider events are handled
  m_lastUpdateMs = static_cast<double>(timer.nsecsElapsed()) / 1e6;
  emit pointShown();
}

void EvaluatePane::updateDeferred() {
  QElapsedTimer timer;
  timer.start();
  updateThresholdChart();
  updatePreview();
  m_lastDeferredMs = static_cast<double>(timer.nsecsElapsed()) / 1e6;
}

void EvaluatePane::updateThresholdChart() {
  m_tMarker->replace({QPointF(threshold(), 0), QPointF(threshold(), 100)});
  if (m_points && !m_points->hasDraws(subsample())) return;  // drawn when the draws arrive
  // The curve depends on the sub-sample only: a threshold move just moves the marker.
  const std::int64_t rate = m_points ? millionths(subsample()) : -1;
  if (rate == m_chartRate) return;
  m_chartRate = rate;
  if (!m_points) {
    m_tAcc->clear();
    m_tComp->clear();
    m_thresholdChart->setTitle(thresholdChartTitle(std::nullopt));
    return;
  }
  m_thresholdChart->setTitle(thresholdChartTitle(subsample()));  // the rate of the curve drawn
  auto it = m_curves.find(rate);
  if (it == m_curves.end()) {  // draws made on this thread (preview of an uncached rate): compute here
    QList<QPointF> acc, comp;
    for (double t : chartThresholds()) {
      const SweepPointEvaluator::Point p = m_points->evaluate(subsample(), t);
      if (p.accuracy.n > 0) acc << QPointF(t, 100 * p.accuracy.mean);
      if (p.completeness.n > 0) comp << QPointF(t, 100 * p.completeness.mean);
    }
    it = m_curves.emplace(rate, std::make_pair(acc, comp)).first;
  }
  m_tAcc->replace(it->second.first);
  m_tComp->replace(it->second.second);
}

void EvaluatePane::updateSubsampleChart() {
  QList<QPointF> acc, comp;
  if (m_table) {
    const std::int64_t t = millionths(threshold());
    for (const SweepPoint& p : m_table->points) {
      if (p.protocol != "thesis" || millionths(p.threshold) != t) continue;
      if (p.accuracy.n > 0) acc << QPointF(p.subsample, 100 * p.accuracy.mean);
      if (p.completeness.n > 0) comp << QPointF(p.subsample, 100 * p.completeness.mean);
    }
  }
  m_sAcc->replace(acc);
  m_sComp->replace(comp);
  m_subsampleChart->setTitle(subsampleChartTitle(m_table ? std::optional<double>(threshold()) : std::nullopt));
  m_sMarker->replace({QPointF(subsample(), 0), QPointF(subsample(), 100)});
}

void EvaluatePane::fillTables() {
  for (QTableWidget* t : {m_accuracyTable, m_completenessTable})
    for (int r = 0; r < t->rowCount(); ++r)
      for (int c = 0; c < t->columnCount(); ++c) t->setItem(r, c, new QTableWidgetItem(m_table ? tr("n/a") : QString()));
  if (!m_table) return;
  const auto& rows = tableSubsamples();
  const auto& cols = tableThresholds();
  auto fill = [&](QTableWidget* t, bool accuracy) {
    std::vector<std::tuple<int, int, double>> cells;
    for (const SweepPoint& p : m_table->points) {
      if (p.protocol != "thesis") continue;
      const auto r = std::find_if(rows.begin(), rows.end(), [&](double v) { return millionths(v) == millionths(p.subsample); });
      const auto c = std::find_if(cols.begin(), cols.end(), [&](double v) { return millionths(v) == millionths(p.threshold); });
      if (r == rows.end() || c == cols.end()) continue;
      const SweepStat& s = accuracy ? p.accuracy : p.completeness;
      if (s.n == 0) continue;
      cells.emplace_back(static_cast<int>(r - rows.begin()), static_cast<int>(c - cols.begin()), s.mean);
    }
    for (const auto& [r, c, v] : cells) {
      auto* item = new QTableWidgetItem(QStringLiteral("%1%").arg(100 * v, 0, 'f', 2));
      item->setData(Qt::UserRole, v);
      item->setBackground(scoreColor(v));
      item->setForeground(Qt::black);
      item->setTextAlignment(Qt::AlignCenter);
      t->setItem(r, c, item);
    }
  };
  fill(m_accuracyTable, true);
  fill(m_completenessTable, false);
}

QString EvaluatePane::tablesCsv() const {
  QString out;
  auto block = [&](const QString& name, QTableWidget* t) {
    out += name;
    for (double v : tableThresholds()) out += QStringLiteral(",%1").arg(v);
    out += '\n';
    for (int r = 0; r < t->rowCount(); ++r) {
      out += QString::number(tableSubsamples()[static_cast<std::size_t>(r)]);
      for (int c = 0; c < t->columnCount(); ++c) {
        const QTableWidgetItem* item = t->item(r, c);
        const QVariant v = item ? item->data(Qt::UserRole) : QVariant();
        out += ',';
        if (v.isValid()) out += QString::number(v.toDouble(), 'f', 6);
      }
      out += '\n';
    }
  };
  block(QStringLiteral("accuracy"), m_accuracyTable);
  out += '\n';
  block(QStringLiteral("completeness"), m_completenessTable);
  return out;
}

QString EvaluatePane::exportRefusal(const QString& path) const {
  try {
    checkOutputOutsideDrives(path.toStdString(), {trainDrive().toStdString(), testDrive().toStdString()});
  } catch (const InputError& e) {
    return QString::fromStdString(e.what());
  }
  return {};
}

bool EvaluatePane::warnIfRefused(const QString& path) {
  const QString why = exportRefusal(path);
  if (!why.isEmpty()) QMessageBox::warning(this, tr("Export"), why);
  return !why.isEmpty();
}

bool EvaluatePane::exportTablesCsv(const QString& path) const {
  if (!exportRefusal(path).isEmpty()) return false;
  QSaveFile f(path);  // written to a temporary and renamed: never a half-written file
  if (!f.open(QIODevice::WriteOnly | QIODevice::Text)) return false;
  f.write(tablesCsv().toUtf8());
  return f.commit();
}

bool EvaluatePane::exportChart(QChartView* chart, const QString& path) const {
  if (!exportRefusal(path).isEmpty()) return false;
  const QSize size = chart->size().expandedTo(QSize(640, 420));
  if (path.endsWith(".svg", Qt::CaseInsensitive)) {
    QSvgGenerator svg;
    svg.setFileName(path);
    svg.setSize(size);
    svg.setViewBox(QRect(QPoint(0, 0), size));
    svg.setTitle(chart->chart()->title());
    QPainter p(&svg);
    chart->render(&p, QRectF(QPointF(0, 0), size));
    return p.end();
  }
  QImage img(size, QImage::Format_RGB32);
  img.fill(Qt::white);
  {
    QPainter p(&img);
    p.setRenderHint(QPainter::Antialiasing);
    chart->render(&p, QRectF(QPointF(0, 0), size));
  }
  return img.save(path);
}

void EvaluatePane::setPreviewFrame(int frame, const QImage& image, std::optional<double> shiftX) {
  m_previewFrame = frame;
  m_previewImage = image;
  m_previewBase = image.isNull() ? QImage() : image.convertToFormat(QImage::Format_RGB32);
  m_previewShift = shiftX;
  updatePreview();
}

void EvaluatePane::updatePreview() {
  m_previewLabels.release();
  if (m_previewImage.isNull()) {
    m_preview->setImage({});
    return;
  }
  const cv::Size size(m_previewImage.width(), m_previewImage.height());
  if (!m_points || m_data->frameSize() != size) {
    m_preview->setImage(m_previewImage);
    m_previewInfo->setText(m_points ? tr("Frame %1 is not the size of the loaded drives' frames.").arg(m_previewFrame)
                                    : tr("Frame %1 — load drives to preview its auto-annotation.").arg(m_previewFrame));
    return;
  }
  if (!m_points->hasDraws(subsample())) return;  // updated when the draws arrive
  const MovementClassifier classifier(m_options.classes);
  const MovementClass cls = classifier.classify(m_previewShift.value_or(0.0), size.width);
  const std::vector<CellCounts>& cells =
      m_points->grids(subsample()).at(static_cast<std::size_t>(classifier.index(cls)));
  const ThresholdRule rule(threshold());
  // The cells the evaluation scores (those meeting the region of interest), expanded
  // to their pixels; the rest stays unannotated.
  const SweepData& d = *m_data;
  const int cell = m_options.cell, cols = d.c1 - d.c0;
  std::vector<uchar> cellLabel(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) cellLabel[i] = static_cast<uchar>(rule.classify(cells[i], m_options.weights));
  m_previewLabels = cv::Mat::zeros(size, CV_8UC1);
  for (int y = d.r0 * cell; y < std::min(d.r1 * cell, size.height); ++y) {
    uchar* row = m_previewLabels.ptr<uchar>(y);
    const uchar* cl = cellLabel.data() + static_cast<std::size_t>((y / cell - d.r0) * cols);
    for (int x = d.c0 * cell; x < std::min(d.c1 * cell, size.width); ++x) row[x] = cl[x / cell - d.c0];
  }
  m_preview->setImage(labelOverlay(m_previewBase, m_previewLabels, 0.45));
  m_previewInfo->setText(tr("Frame %1, class %2%3: its grid at threshold %4, sub-sample %5 (draw 1).")
                             .arg(m_previewFrame)
                             .arg(QString::fromStdString(classifier.name(cls)))
                             .arg(m_previewShift ? QString() : tr(" (no movement estimate: Center)"))
                             .arg(threshold(), 0, 'f', 2)
                             .arg(subsample(), 0, 'f', 2));
}

}  // namespace digihead
