// granflow study: numerical settings swept, each point's cost and its error
// against the most accurate one (apps/granflow/study.cpp).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "sweep.hpp"

namespace granflow {

// granflow study SCENE --vary KEY=V1,V2,... [--vary ...] [--output DIR] [--jobs N]
//                [--threads N] [--allow-scene-plugins]
// The first value of every --vary is the most accurate: point 0 is the
// reference. Returns the sweep's exit code.
int cmd_study(const std::vector<std::string>& args, const SweepContext& context);

// The rows of a CSV file, quoted fields ("a, b", "" for a quote) unquoted.
std::vector<std::vector<std::string>> read_csv_file(const std::filesystem::path& file);

}  // namespace granflow
