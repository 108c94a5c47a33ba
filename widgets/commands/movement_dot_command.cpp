#include "commands/movement_dot_command.h"

#include "session/drive_session.h"

namespace digihead {

MovementDotCommand::MovementDotCommand(DriveSession* session, int frame, std::optional<MovementDot> before,
                                       std::optional<MovementDot> after, const QString& text, QUndoCommand* parent)
    : QUndoCommand(text, parent), m_session(session), m_frame(frame), m_before(std::move(before)),
      m_after(std::move(after)) {}

void MovementDotCommand::redo() { apply(m_after); }
void MovementDotCommand::undo() { apply(m_before); }

void MovementDotCommand::apply(const std::optional<MovementDot>& dot) {
  if (dot) m_session->setMovementDot(*dot);
  else m_session->removeMovementDot(m_frame);
}

}  // namespace digihead
