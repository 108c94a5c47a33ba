#pragma once

#include <string>

#include "common/progress.h"
#include "interrupt_guard.h"

namespace digihead::cli {

/// How a long command reports and stops: Ctrl-C becomes a stop request
/// between items (finished outputs stay whole), and each stage's progress
/// goes to stderr as a bar when it is a terminal, or to stdout as JSON lines
/// {"stage", "done", "total"} with --json; nothing with --quiet. One per
/// command run; it holds the Ctrl-C handler for its lifetime.
class CommandProgress {
 public:
  enum class Style { Bar, JsonLines, Quiet };
  explicit CommandProgress(Style style);
  /// Style from the usual flags: --quiet wins, then --json.
  static Style styleFor(bool json, bool quiet) { return quiet ? Style::Quiet : json ? Style::JsonLines : Style::Bar; }

  /// A JobControl for one stage ("movement", "grids", "annotate", …) that
  /// stops on Ctrl-C and reports under that name.
  JobControl stage(const std::string& name) const;
  bool interrupted() const { return m_interrupt.interrupted(); }

 private:
  Style m_style;
  bool m_tty;
  InterruptStopper m_interrupt;
};

}  // namespace digihead::cli
