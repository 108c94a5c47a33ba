#include "appearance_forest_options.h"

namespace digihead::cli {

void AppearanceForestOptions::addTo(CLI::App* cmd, const std::string& helpPrefix) {
  cmd->add_option("--trees", trees, helpPrefix + "Trees in the forest")->capture_default_str();
  cmd->add_option("--depth", depth, helpPrefix + "Maximum tree depth")->capture_default_str();
  cmd->add_option("--cap", cap, helpPrefix + "Training samples kept per label")->capture_default_str();
  cmd->add_flag("--no-prior", noPrior, helpPrefix + "Leave the grid prior feature out (0.5 everywhere)");
}

bool AppearanceForestOptions::given(const CLI::App* cmd) {
  return cmd->count("--trees") + cmd->count("--depth") + cmd->count("--cap") + cmd->count("--no-prior") > 0;
}

AppearanceOptions AppearanceForestOptions::appearance(int block, std::uint64_t seed) const {
  AppearanceOptions o;
  o.block = block;
  o.capPerLabel = cap;
  o.usePrior = !noPrior;
  o.forest.trees = trees;
  o.forest.maxDepth = depth;
  o.forest.seed = seed;
  return o;
}

}  // namespace digihead::cli
