#pragma once

#include <QImage>
#include <QWidget>
#include <map>

#include "movement/movement_classifier.h"
#include "views/movement_frame_view.h"

class QCheckBox;
class QLabel;
class QUndoStack;

namespace digihead {

class DriveSession;

/// The movement-dot pane (thesis Figures 11 and 13): frame t−lag beside frame
/// t, each with its centre line. A click on frame t places the aqua dot where
/// the centre of frame t−lag is now seen; drag adjusts it, deleteDot()
/// removes it. Every change is one undo step. The dots are the session's
/// (DriveSession saves each change at once); the pane shows them as the
/// session reports them and clears its undo steps and suggestions when
/// another drive opens.
class MovementPane : public QWidget {
  Q_OBJECT
 public:
  explicit MovementPane(DriveSession* session, QWidget* parent = nullptr);

  /// Shows frame t and frame t−lag (a null image when t−lag is not in the drive).
  /// A non-empty error says why a listed frame is blank (it cannot be decoded);
  /// the pane names it instead of showing an empty view.
  void setFrames(int frame, const QImage& previous, const QImage& current, const QString& previousError = {},
                 const QString& currentError = {});
  void setClassifier(const MovementClassifier& c);

  int frame() const { return m_frame; }
  QUndoStack* undoStack() const { return m_undo; }
  MovementFrameView* previousView() const { return m_previous; }
  MovementFrameView* currentView() const { return m_current; }

  /// Slot for a movement detector: its estimate for frame `frame` and the
  /// point vectors behind it. Shown while that frame is current.
  void setSuggestion(int frame, const MovementSuggestion& s);
  void clearSuggestions();
  void clearSuggestion(int frame);
  bool hasSuggestion() const;
  /// The suggestion held for `frame`, or null.
  const MovementSuggestion* suggestion(int frame) const;

  void setShowBands(bool on);
  void setShowSuggestion(bool on);
  bool showBands() const;
  bool showSuggestion() const;

  /// Places the dot of the current frame (image coordinates), as a click does.
  /// Refused (false, dotRefused()) where frame t − lag is not shown: not in
  /// the drive (t < first frame + lag, a gap) or unreadable, so there is no
  /// centre to find.
  bool placeDot(QPointF dot);
  /// Removes the current frame's dot; false if it had none.
  bool deleteDot();
  /// Takes the suggestion as the dot and asks to move on; false if there is none.
  bool acceptSuggestion();

 signals:
  /// The suggestion overlay was switched on or off.
  void showSuggestionChanged(bool on);
  /// The user accepted a suggestion: go to the next frame to annotate.
  void advanceRequested();
  /// A dot was not placed; the message says why.
  void dotRefused(const QString& message);

 private:
  void driveOpened();
  void refresh();
  /// The open drive's movement lag and frame size (the defaults while none is open).
  int lag() const;
  QSize frameSize() const;

  DriveSession* m_session;
  MovementClassifier m_classifier;
  int m_frame = 0;
  QString m_previousError, m_currentError;  // why frame t − lag / t is blank (unreadable)
  std::map<int, MovementSuggestion> m_suggestions;
  MovementFrameView* m_previous;
  MovementFrameView* m_current;
  QLabel* m_info;
  QCheckBox* m_bandsBox;
  QCheckBox* m_suggestionBox;
  QUndoStack* m_undo;
};

}  // namespace digihead
