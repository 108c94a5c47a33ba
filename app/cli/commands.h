#pragma once

#include <CLI/CLI.hpp>

namespace digihead::cli {

// Each sub-command lives in its own command_<name>.cpp and registers itself
// here; the callback runs the command and throws on failure (main() turns
// exceptions into a message on stderr and a non-zero exit).
void addInfoCommand(CLI::App& app);

}  // namespace digihead::cli
