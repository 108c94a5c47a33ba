#pragma once

#include <QString>

namespace digihead {

/// "1 frame" / "2 frames": `one` or `many` with n in place of %1. Qt's
/// tr("%n frame(s)") needs a translation loaded to say "frame" or "frames";
/// the workbench ships none, so it would show "1 frame(s)".
inline QString counted(long long n, const QString& one, const QString& many) { return (n == 1 ? one : many).arg(n); }

}  // namespace digihead
