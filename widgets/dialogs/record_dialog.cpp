#include "dialogs/record_dialog.h"

#include <QCheckBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>

#include "jobs/job_runner.h"
#include "views/frame_view.h"
#include "views/image_convert.h"

namespace digihead {

RecordDialog::RecordDialog(JobRunner* jobs, QWidget* parent) : QDialog(parent), m_jobs(jobs) {
  if (m_jobs) m_stopLane = m_jobs->addLane(QStringLiteral("recording stop"));
  setObjectName("recordDialog");
  setWindowTitle(tr("Record a Drive"));
  m_camera = new QLineEdit("0");
  m_camera->setObjectName("recordCamera");
  m_camera->setToolTip(tr("A device index (0), a device or video file, a URL, or a GStreamer pipeline ending in an appsink"));
  m_accel = new QLineEdit;
  m_accel->setObjectName("recordAccel");
  m_accel->setPlaceholderText(tr("none: frames only"));
  m_accel->setToolTip(tr("The accelerometer's line stream: a serial device, pty, FIFO or file"));
  m_outEdit = new QLineEdit;
  m_outEdit->setObjectName("recordOut");
  m_outEdit->setPlaceholderText(tr("a new, empty folder"));
  auto* browse = new QToolButton;
  browse->setText(tr("…"));
  connect(browse, &QToolButton::clicked, this, [this] {
    const QString dir = QFileDialog::getExistingDirectory(this, tr("Drive folder"));
    if (!dir.isEmpty()) m_outEdit->setText(dir);
  });
  auto* outRow = new QHBoxLayout;
  outRow->addWidget(m_outEdit, 1);
  outRow->addWidget(browse);
  m_fps = new QDoubleSpinBox;
  m_fps->setRange(1, 240);
  m_fps->setValue(30);
  m_duration = new QDoubleSpinBox;
  m_duration->setRange(0, 24 * 3600);
  m_duration->setSuffix(tr(" s"));
  m_duration->setSpecialValueText(tr("until stopped"));
  m_video = new QCheckBox(tr("One Motion-JPEG video instead of JPEG files"));
  m_startStop = new QPushButton(tr("Start"));
  m_startStop->setObjectName("recordStartStop");
  connect(m_startStop, &QPushButton::clicked, this, [this] {
    if (isRecording()) stop();
    else start();
  });
  m_status = new QLabel(tr("Not recording."));
  m_status->setObjectName("recordStatus");
  m_status->setWordWrap(true);
  m_preview = new FrameView;
  m_preview->setObjectName("recordPreview");
  m_preview->setMinimumSize(320, 240);
  auto* form = new QFormLayout;
  form->addRow(tr("Camera"), m_camera);
  form->addRow(tr("Accelerometer"), m_accel);
  form->addRow(tr("Drive folder"), outRow);
  form->addRow(tr("Frame rate"), m_fps);
  form->addRow(tr("Duration"), m_duration);
  form->addRow(m_video);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close);
  buttons->addButton(m_startStop, QDialogButtonBox::ActionRole);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(form);
  layout->addWidget(m_preview, 1);
  layout->addWidget(m_status);
  layout->addWidget(buttons);
  m_poll = new QTimer(this);
  m_poll->setInterval(100);
  connect(m_poll, &QTimer::timeout, this, &RecordDialog::poll);
  connect(this, &QDialog::rejected, this, [this] {
    if (isRecording()) stop();
  });
}

RecordDialog::~RecordDialog() {
  if (m_jobs) m_jobs->removeLane(m_stopLane);  // waits for a stop running
  if (m_recorder) m_recorder->stop();          // returns at once if it has stopped
}

void RecordDialog::setCamera(const QString& camera) { m_camera->setText(camera); }
void RecordDialog::setAccelerometer(const QString& path) { m_accel->setText(path); }
void RecordDialog::setOutput(const QString& dir) { m_outEdit->setText(dir); }
void RecordDialog::setFps(double fps) { m_fps->setValue(fps); }
void RecordDialog::setDuration(double seconds) { m_duration->setValue(seconds); }
QString RecordDialog::statusText() const { return m_status->text(); }

bool RecordDialog::start() {
  if (m_recorder) return true;
  RecordParams p;
  p.camera = m_camera->text().toStdString();
  p.accel = m_accel->text().toStdString();
  p.out = m_outEdit->text().toStdString();
  p.fps = m_fps->value();
  p.durationS = m_duration->value();
  p.video = m_video->isChecked();
  if (p.out.empty()) {
    m_status->setText(tr("Choose a folder for the new drive."));
    return false;
  }
  auto recorder = std::make_shared<DriveRecorder>(p);
  try {
    recorder->start();  // opens the camera: quick for files and devices
  } catch (const std::exception& e) {
    m_status->setText(tr("Cannot record: %1").arg(QString::fromLocal8Bit(e.what())));
    return false;
  }
  m_recorder = std::move(recorder);
  m_out = m_outEdit->text();
  m_startStop->setText(tr("Stop"));
  for (QWidget* w : {static_cast<QWidget*>(m_camera), static_cast<QWidget*>(m_accel), static_cast<QWidget*>(m_outEdit),
                     static_cast<QWidget*>(m_fps), static_cast<QWidget*>(m_duration), static_cast<QWidget*>(m_video)})
    w->setEnabled(false);
  m_poll->start();
  poll();
  return true;
}

void RecordDialog::poll() {
  if (!m_recorder) return;
  m_stats = m_recorder->stats();
  const cv::Mat frame = m_recorder->latestFrame();
  if (!frame.empty()) m_preview->setImage(toQImage(frame));
  m_status->setText(tr("%1 s: %2 frames captured, %3 written, %4 dropped, %5 late; %6 accelerometer samples%7")
                        .arg(m_stats.elapsedS, 0, 'f', 1)
                        .arg(m_stats.framesCaptured)
                        .arg(m_stats.framesWritten)
                        .arg(m_stats.framesDropped)
                        .arg(m_stats.framesLate)
                        .arg(m_stats.accelSamples)
                        .arg(m_stats.running ? QString() : tr(" — %1").arg(QString::fromStdString(m_stats.endReason))));
  if (!m_stats.running) stop();  // the camera ended or the duration passed
}

void RecordDialog::stop() {
  if (!m_recorder || m_stopping) return;
  m_poll->stop();
  m_startStop->setEnabled(false);
  m_status->setText(tr("Stopping: writing the frames still queued…"));
  if (!m_jobs) {  // only while the window shuts down
    m_recorder->stop();
    finishStop();
    return;
  }
  m_stopping = true;
  m_jobs->enqueue(
      m_stopLane,
      [recorder = m_recorder](const JobControl&) {
        recorder->stop();
        return QVariant();
      },
      [this](const JobResult&) { finishStop(); });
}

void RecordDialog::finishStop() {
  m_stopping = false;
  if (!m_recorder) return;
  m_stats = m_recorder->stats();
  m_recorder.reset();
  m_startStop->setEnabled(true);
  m_startStop->setText(tr("Start"));
  for (QWidget* w : {static_cast<QWidget*>(m_camera), static_cast<QWidget*>(m_accel), static_cast<QWidget*>(m_outEdit),
                     static_cast<QWidget*>(m_fps), static_cast<QWidget*>(m_duration), static_cast<QWidget*>(m_video)})
    w->setEnabled(true);
  m_status->setText(tr("Recorded %1 frames into %2 (%3).")
                        .arg(m_stats.framesWritten)
                        .arg(m_out)
                        .arg(QString::fromStdString(m_stats.endReason)));
  emit recorded(m_out);
}

}  // namespace digihead
