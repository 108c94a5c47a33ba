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
  bool noPrior = false, noCalibrate = false;
  std::string features = "rich", learner = "forest";
  int rounds = 200, boostedDepth = 6, smooth = 2;

  /// Adds --trees, --depth, --cap, --no-prior, --features, --learner, --rounds
  /// and --boosted-depth to `cmd`, each help text after `helpPrefix`.
  void addTo(CLI::App* cmd, const std::string& helpPrefix = "");
  /// Whether any of them was given on `cmd`'s command line.
  static bool given(const CLI::App* cmd);
  /// The AppearanceOptions of these values with block size `block` and forest seed `seed`.
  /// @throws std::invalid_argument for an unknown feature set or learner
  AppearanceOptions appearance(int block, std::uint64_t seed) const;
  /// The options of one ablation variant: "baseline" (the plain forest of
  /// issue 24: plain features, 50 trees of depth ≤ 12, no smoothing or calibration) or
  /// FEATURES[:forest|boosted][:sN (smoothing radius)][:cal|:nocal],
  /// the rest from these values.
  AppearanceOptions variant(const std::string& spec, int block, std::uint64_t seed) const;
};

}  // namespace digihead::cli
