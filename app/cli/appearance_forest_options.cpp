#include "appearance_forest_options.h"

namespace digihead::cli {

void AppearanceForestOptions::addTo(CLI::App* cmd, const std::string& helpPrefix) {
  cmd->add_option("--trees", trees, helpPrefix + "Trees in the forest")->capture_default_str();
  cmd->add_option("--depth", depth, helpPrefix + "Maximum tree depth")->capture_default_str();
  cmd->add_option("--cap", cap, helpPrefix + "Training samples kept per label")->capture_default_str();
  cmd->add_flag("--no-prior", noPrior, helpPrefix + "Leave the grid prior feature out (0.5 everywhere)");
  std::string words;
  for (const std::string& w : FeatureSet::specWords()) words += (words.empty() ? "" : ", ") + w;
  cmd->add_option("--features", features, helpPrefix + "Feature set: a preset or groups joined by + and - (" + words + ")")
      ->capture_default_str();
  cmd->add_option("--learner", learner, helpPrefix + "forest (ours) or boosted (XGBoost gradient-boosted trees)")
      ->capture_default_str();
  cmd->add_option("--smooth", smooth, helpPrefix + "Box filter radius (blocks) over the confidence map; 0 = none")
      ->capture_default_str();
  cmd->add_flag("--no-calibrate", noCalibrate,
                helpPrefix + "Use the learner's raw score and the mean with the grid (no out-of-fold fit: 3 fewer learners)");
  cmd->add_option("--rounds", rounds, helpPrefix + "Boosting rounds (--learner boosted)")->capture_default_str();
  cmd->add_option("--boosted-depth", boostedDepth, helpPrefix + "Tree depth of the boosted learner")->capture_default_str();
}

bool AppearanceForestOptions::given(const CLI::App* cmd) {
  return cmd->count("--trees") + cmd->count("--depth") + cmd->count("--cap") + cmd->count("--no-prior") +
             cmd->count("--features") + cmd->count("--learner") + cmd->count("--rounds") + cmd->count("--boosted-depth") + cmd->count("--smooth") + cmd->count("--no-calibrate") >
         0;
}

AppearanceOptions AppearanceForestOptions::appearance(int block, std::uint64_t seed) const {
  AppearanceOptions o;
  o.block = block;
  o.capPerLabel = cap;
  o.usePrior = !noPrior;
  o.forest.trees = trees;
  o.forest.maxDepth = depth;
  o.forest.seed = seed;
  o.features = FeatureSet::parse(features);
  o.learner = parseAppearanceLearner(learner);
  if (rounds < 1 || boostedDepth < 1) throw std::invalid_argument("--rounds and --boosted-depth must be at least 1");
  o.boosted.rounds = rounds;
  o.boosted.maxDepth = boostedDepth;
  o.smoothRadius = smooth;
  o.calibrate = !noCalibrate;
  return o;
}

AppearanceOptions AppearanceForestOptions::variant(const std::string& spec, int block, std::uint64_t seed) const {
  AppearanceOptions o = appearance(block, seed);
  if (spec == "baseline") {
    o.features = FeatureSet::parse("plain");
    o.learner = AppearanceLearner::Forest;
    o.forest.trees = 50;
    o.forest.maxDepth = 12;
    o.smoothRadius = 0;
    o.calibrate = false;
    return o;
  }
  // FEATURES[:forest|boosted][:sN][:cal]
  std::size_t colon = spec.find(':');
  o.features = FeatureSet::parse(spec.substr(0, colon));
  while (colon != std::string::npos) {
    const std::size_t next = spec.find(':', colon + 1);
    const std::string part = spec.substr(colon + 1, next == std::string::npos ? std::string::npos : next - colon - 1);
    if (part.size() > 1 && part[0] == 's' && part.find_first_not_of("0123456789", 1) == std::string::npos)
      o.smoothRadius = std::stoi(part.substr(1));
    else if (part == "cal" || part == "nocal")
      o.calibrate = part == "cal";
    else
      o.learner = parseAppearanceLearner(part);
    colon = next;
  }
  return o;
}

}  // namespace digihead::cli
