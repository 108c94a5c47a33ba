#include "commands/movement_dot_command.h"

namespace digihead {

MovementDotCommand::MovementDotCommand(Apply apply, int frame, std::optional<MovementDot> before,
                                       std::optional<MovementDot> after, const QString& text, QUndoCommand* parent)
    : QUndoCommand(text, parent), m_apply(std::move(apply)), m_frame(frame), m_before(std::move(before)),
      m_after(std::move(after)) {}

void MovementDotCommand::redo() { m_apply(m_frame, m_after); }
void MovementDotCommand::undo() { m_apply(m_frame, m_before); }

}  // namespace digihead
