#pragma once

#include <string>

namespace digihead {

/// Shortest decimal text that reads back to exactly the same double, so CSV
/// files round-trip bit for bit and stay readable ("0.5", not "0.500000").
std::string formatNumber(double v);

}  // namespace digihead
