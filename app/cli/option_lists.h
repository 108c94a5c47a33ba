#pragma once

#include <string>
#include <vector>

#include "pgrid/pgrid_set.h"

namespace digihead::cli {

/// The items of a separated list option ("a,b,c" → {"a", "b", "c"}; "" → {}).
std::vector<std::string> splitList(const std::string& text, char separator = ',');

/// A comma list of fractions in (0, 1], e.g. --completeness 0.5,0.7.
/// @throws std::invalid_argument naming `option` for an item that is not a number or not in (0, 1]
std::vector<double> fractionList(const std::string& text, const std::string& option);

/// A comma list of grid modes (thesis, single, shrink).
/// @throws std::invalid_argument for an unknown mode
std::vector<GridMode> gridModeList(const std::string& text);

}  // namespace digihead::cli
