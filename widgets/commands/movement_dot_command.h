#pragma once

#include <QUndoCommand>
#include <optional>

#include "drive/annotation_store.h"

namespace digihead {

class DriveSession;

/// Places, moves, removes or accepts the movement dot of one frame. Holds the
/// dot before and after (nullopt = no dot) and sets it in the session, which
/// owns the dots and saves them. One command per user action: a drag is one
/// step, pushed on release. The stack holding it is cleared when another
/// drive opens, so it never edits a drive it was not made on.
class MovementDotCommand : public QUndoCommand {
 public:
  MovementDotCommand(DriveSession* session, int frame, std::optional<MovementDot> before, std::optional<MovementDot> after,
                     const QString& text, QUndoCommand* parent = nullptr);

  void redo() override;
  void undo() override;
  int frame() const { return m_frame; }

 private:
  void apply(const std::optional<MovementDot>& dot);

  DriveSession* m_session;
  int m_frame;
  std::optional<MovementDot> m_before;
  std::optional<MovementDot> m_after;
};

}  // namespace digihead
