#pragma once

#include <string>

#include "common/progress.h"

namespace digihead::cli {

/// A progress callback that redraws one line on stderr ("stage [####....] done/total")
/// when stderr is a terminal, at most once a percent; nothing otherwise or when `quiet`.
ProgressFn progressLine(const std::string& stage, bool quiet);

}  // namespace digihead::cli
