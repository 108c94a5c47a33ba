#pragma once

#include <QUndoCommand>
#include <functional>
#include <optional>

#include "drive/annotation_store.h"

namespace digihead {

/// Places, moves, removes or accepts the movement dot of one frame. Holds the
/// dot before and after (nullopt = no dot) and hands them to `apply`, which
/// updates the model and saves it. One command per user action: a drag is
/// one step, pushed on release.
class MovementDotCommand : public QUndoCommand {
 public:
  using Apply = std::function<void(int frame, const std::optional<MovementDot>& dot)>;

  MovementDotCommand(Apply apply, int frame, std::optional<MovementDot> before, std::optional<MovementDot> after,
                     const QString& text, QUndoCommand* parent = nullptr);

  void redo() override;
  void undo() override;
  int frame() const { return m_frame; }

 private:
  Apply m_apply;
  int m_frame;
  std::optional<MovementDot> m_before;
  std::optional<MovementDot> m_after;
};

}  // namespace digihead
