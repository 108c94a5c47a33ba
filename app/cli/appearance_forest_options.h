#pragma once

#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>

#include "appearance/appearance_model.h"

namespace digihead::cli {

/// The training options train-appearance, evaluate-appearance and
/// sweep --annotator classifier share (one place for their names, defaults and help).
struct AppearanceForestOptions {
  int trees = 24, depth = 12;
  std::size_t cap = 25000;
  bool noPrior = false;

  /// Adds --trees, --depth, --cap and --no-prior to `cmd`, each help text after `helpPrefix`.
  void addTo(CLI::App* cmd, const std::string& helpPrefix = "");
  /// Whether any of them was given on `cmd`'s command line.
  static bool given(const CLI::App* cmd);
  /// The AppearanceOptions of these values with block size `block` and forest seed `seed`.
  AppearanceOptions appearance(int block, std::uint64_t seed) const;
};

}  // namespace digihead::cli
