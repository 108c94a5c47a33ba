#include "panes/movement_pane.h"

#include <QCheckBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QSplitter>
#include <QUndoStack>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "commands/movement_dot_command.h"
#include "common/image_geometry.h"
#include "session/drive_session.h"
#include "views/counted_text.h"

namespace digihead {

namespace {
double roundCentipixel(double v) { return std::round(v * 100.0) / 100.0; }
constexpr int kLagWithoutDrive = 10;  // a drive's default movement_lag
}  // namespace

MovementPane::MovementPane(DriveSession* session, QWidget* parent) : QWidget(parent), m_session(session) {
  setObjectName("movementPane");
  m_undo = new QUndoStack(this);
  m_previous = new MovementFrameView(false, this);
  m_previous->setObjectName("movementPreviousView");
  m_current = new MovementFrameView(true, this);
  m_current->setObjectName("movementCurrentView");
  auto* split = new QSplitter(Qt::Horizontal, this);
  split->addWidget(m_previous);
  split->addWidget(m_current);
  split->setChildrenCollapsible(false);

  m_info = new QLabel(this);
  m_info->setObjectName("movementInfo");
  m_info->setTextInteractionFlags(Qt::TextSelectableByMouse);
  m_bandsBox = new QCheckBox(tr("Class bands"), this);
  m_bandsBox->setObjectName("movementShowBands");
  m_bandsBox->setChecked(true);
  m_bandsBox->setFocusPolicy(Qt::NoFocus);
  m_suggestionBox = new QCheckBox(tr("Detector suggestion"), this);
  m_suggestionBox->setObjectName("movementShowSuggestion");
  m_suggestionBox->setChecked(true);
  m_suggestionBox->setFocusPolicy(Qt::NoFocus);
  auto* bar = new QHBoxLayout;
  bar->addWidget(m_info, 1);
  bar->addWidget(m_bandsBox);
  bar->addWidget(m_suggestionBox);

  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->addWidget(split, 1);
  layout->addLayout(bar);

  connect(m_current, &MovementFrameView::dotEdited, this, &MovementPane::placeDot);
  connect(m_bandsBox, &QCheckBox::toggled, this, &MovementPane::setShowBands);
  connect(m_suggestionBox, &QCheckBox::toggled, this, &MovementPane::setShowSuggestion);
  connect(m_session, &DriveSession::driveOpened, this, &MovementPane::driveOpened);
  connect(m_session, &DriveSession::movementDotsChanged, this, &MovementPane::refresh);
  m_current->setBands(&m_classifier);
  refresh();
}

void MovementPane::driveOpened() {
  // The undo steps and suggestions were the previous drive's.
  m_suggestions.clear();
  m_undo->clear();
  refresh();
}

int MovementPane::lag() const { return m_session->drive() ? m_session->drive()->movementLag() : kLagWithoutDrive; }

QSize MovementPane::frameSize() const {
  if (!m_session->isOpen()) return {};
  const cv::Size size = m_session->frames().frameSize();
  return QSize(size.width, size.height);
}

void MovementPane::setFrames(int frame, const QImage& previous, const QImage& current, const QString& previousError,
                             const QString& currentError) {
  m_frame = frame;
  m_previousError = previous.isNull() ? previousError : QString();
  m_currentError = current.isNull() ? currentError : QString();
  m_previous->setImage(previous);
  m_current->setImage(current);
  const int lag = this->lag();
  m_previous->setCaption(!m_previousError.isEmpty() ? tr("t − %1 = frame %2: cannot be read").arg(lag).arg(frame - lag)
                         : previous.isNull()        ? tr("t − %1: not in the drive").arg(lag)
                                                    : tr("t − %1 = frame %2").arg(lag).arg(frame - lag));
  m_current->setCaption(m_currentError.isEmpty() ? tr("t = frame %1").arg(frame) : tr("t = frame %1: cannot be read").arg(frame));
  refresh();
}

void MovementPane::setClassifier(const MovementClassifier& c) {
  m_classifier = c;
  refresh();
}

void MovementPane::setSuggestion(int frame, const MovementSuggestion& s) {
  m_suggestions[frame] = s;
  if (frame == m_frame) refresh();
}

void MovementPane::clearSuggestions() {
  m_suggestions.clear();
  refresh();
}

void MovementPane::clearSuggestion(int frame) {
  if (m_suggestions.erase(frame) && frame == m_frame) refresh();
}

const MovementSuggestion* MovementPane::suggestion(int frame) const {
  const auto it = m_suggestions.find(frame);
  return it == m_suggestions.end() ? nullptr : &it->second;
}

bool MovementPane::hasSuggestion() const {
  auto it = m_suggestions.find(m_frame);
  return it != m_suggestions.end() && it->second.estimate.valid();
}

void MovementPane::setShowBands(bool on) {
  if (m_bandsBox->isChecked() != on) m_bandsBox->setChecked(on);
  m_current->setBands(on ? &m_classifier : nullptr);
}

void MovementPane::setShowSuggestion(bool on) {
  if (m_suggestionBox->isChecked() != on) m_suggestionBox->setChecked(on);
  if (m_current->showSuggestion() == on) return;
  m_current->setShowSuggestion(on);
  emit showSuggestionChanged(on);
}

bool MovementPane::showBands() const { return m_bandsBox->isChecked(); }

bool MovementPane::showSuggestion() const { return m_suggestionBox->isChecked(); }

bool MovementPane::placeDot(QPointF dot) {
  if (!m_session->isOpen() || m_current->image().isNull()) return false;
  if (m_previous->image().isNull()) {
    emit dotRefused(tr("No dot on frame %1: frame t − %2 is not in the drive.").arg(m_frame).arg(lag()));
    return false;
  }
  MovementDot d;
  d.frame = m_frame;
  d.x = roundCentipixel(dot.x());
  d.y = roundCentipixel(dot.y());
  std::optional<MovementDot> before;
  const MovementDots& dots = m_session->movementDots();
  if (const MovementDot* old = dots.find(m_frame)) {
    before = *old;
    d.extras = old->extras;
  }
  d.extras.resize(dots.extraColumns().size(), 0.0);
  m_undo->push(new MovementDotCommand(m_session, m_frame, before, d, before ? tr("Move dot") : tr("Place dot")));
  return true;
}

bool MovementPane::deleteDot() {
  const MovementDot* old = m_session->movementDots().find(m_frame);
  if (!m_session->isOpen() || !old) return false;
  m_undo->push(new MovementDotCommand(m_session, m_frame, *old, std::nullopt, tr("Delete dot")));
  return true;
}

bool MovementPane::acceptSuggestion() {
  if (!hasSuggestion() || m_current->image().isNull()) return false;
  const MovementEstimate& e = m_suggestions.at(m_frame).estimate;
  const QSize size = frameSize();
  const cv::Point2d c = imageCentre(cv::Size(size.width(), size.height()));
  const double sy = e.shiftY == e.shiftY ? e.shiftY : 0.0;
  if (!placeDot(QPointF(std::clamp(c.x + e.shiftX, 0.0, size.width() - 1.0), std::clamp(c.y + sy, 0.0, size.height() - 1.0))))
    return false;
  emit advanceRequested();
  return true;
}

void MovementPane::refresh() {
  const MovementDots& dots = m_session->movementDots();
  const MovementDot* d = dots.find(m_frame);
  const QSize size = frameSize();
  const int lag = this->lag();
  m_current->setDot(d ? std::optional<QPointF>(QPointF(d->x, d->y)) : std::nullopt);
  auto it = m_suggestions.find(m_frame);
  m_current->setSuggestion(it == m_suggestions.end() ? std::nullopt : std::optional<MovementSuggestion>(it->second));
  QString text;
  if (!m_currentError.isEmpty() || !m_previousError.isEmpty()) {
    // A blank view says why: the frame is listed but cannot be decoded.
    const bool current = !m_currentError.isEmpty();
    m_info->setText(tr("Frame %1 cannot be read (%2); no dot can be placed here.")
                        .arg(current ? m_frame : m_frame - lag)
                        .arg(current ? m_currentError : m_previousError));
    return;
  }
  if (!m_session->isOpen()) {
    text = tr("Open a drive to annotate movement.");
  } else if (d && size.width() > 0) {
    const double shift = d->x - imageCentre(cv::Size(size.width(), size.height())).x;
    const MovementClass cls = m_classifier.classify(shift, size.width());
    text = tr("Dot (%1, %2) · shift %3 px · %4")
               .arg(d->x, 0, 'f', 1)
               .arg(d->y, 0, 'f', 1)
               .arg(shift >= 0 ? "+" + QString::number(shift, 'f', 1) : QString::number(shift, 'f', 1))
               .arg(QString::fromStdString(m_classifier.name(cls)));
  } else if (m_previous->image().isNull() && !m_current->image().isNull()) {
    text = tr("No dot here: frame t − %1 is not in the drive.").arg(lag);
  } else {
    text = tr("Click frame t where the centre of frame t − %1 is now seen.").arg(lag);
  }
  if (it != m_suggestions.end() && it->second.estimate.valid())
    text += tr("  ·  suggestion %1 px (A accepts)").arg(it->second.estimate.shiftX, 0, 'f', 1);
  text += QStringLiteral("  ·  ") + counted(static_cast<long long>(dots.size()), tr("%1 frame annotated"), tr("%1 frames annotated"));
  m_info->setText(text);
}

}  // namespace digihead
