#include "commands/mask_stroke_command.h"

namespace digihead {

MaskStrokeCommand::MaskStrokeCommand(Apply apply, const QRect& rect, cv::Mat before, cv::Mat after,
                                     const QString& text, QUndoCommand* parent)
    : QUndoCommand(text, parent), m_apply(std::move(apply)), m_rect(rect), m_before(std::move(before)),
      m_after(std::move(after)) {}

void MaskStrokeCommand::redo() {
  if (m_firstRedo) {
    m_firstRedo = false;
    return;
  }
  m_apply(m_rect, m_after);
}

void MaskStrokeCommand::undo() { m_apply(m_rect, m_before); }

}  // namespace digihead
