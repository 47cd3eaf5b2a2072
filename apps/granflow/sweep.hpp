// granflow sweep: one scene over a grid of values (apps/granflow/sweep.cpp).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "granflow/user_config.hpp"

namespace granflow {

// What the sweep needs from the command line it was started with: the
// trusted plugin folders (passed on to each run) and the user's config.
struct SweepContext {
  std::vector<std::filesystem::path> plugin_paths;
  UserConfig config;
};

// granflow sweep SCENE --vary KEY=V1,V2,... [--vary ...] [--output DIR] [--jobs N]
//                [--threads N] [--allow-scene-plugins]
// Returns the exit code: 0 when every run finished, 3 when one failed.
int cmd_sweep(const std::vector<std::string>& args, const SweepContext& context);

// The values of one --vary, split at the commas outside brackets and quotes:
// "25 Hz,50 Hz" -> {"25 Hz", "50 Hz"}; "[0, 1],[1, 0]" -> {"[0, 1]", "[1, 0]"}.
std::vector<std::string> split_sweep_values(const std::string& values);

}  // namespace granflow
