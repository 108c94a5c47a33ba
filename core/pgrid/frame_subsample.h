#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include "movement/movement_classifier.h"

namespace digihead {

/// The thesis's sub-sample (5.3.2, reading note 13): per movement class, a
/// seeded random ⌈rate × count⌉ (at least one) of that class's frames.
///
/// Items are indices into the caller's list of frames. The draw for a class
/// depends only on (seed, class, the class's item list): std::mt19937_64
/// seeded with seed ⊕ a per-class constant and a hand-written Fisher–Yates
/// shuffle (the standard distributions differ between libraries), so results
/// are the same on every platform. ⌈rate·count⌉ is taken after subtracting
/// 1e-9 so that 0.7 × 10 is 7, not 8.
///
/// @param byClass items of each class, in a fixed order
/// @param rate    in (0, 1]; @throws std::invalid_argument otherwise
/// @return the chosen items of each class, ascending
std::map<MovementClass, std::vector<std::size_t>> subsampleByClass(
    const std::map<MovementClass, std::vector<std::size_t>>& byClass, double rate, std::uint64_t seed);

/// How many of `count` items a rate keeps: ⌈rate·count⌉, at least 1 (0 if count is 0).
std::size_t subsampleSize(std::size_t count, double rate);

}  // namespace digihead
