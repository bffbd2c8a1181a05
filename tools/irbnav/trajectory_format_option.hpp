#pragma once
// The option naming a trajectory file's form (tools/nav/tum_trajectory.hpp), shared by replay and eval.
#include <string>

#include <CLI/CLI.hpp>

namespace irbnav::tools {

/// `name` takes auto, irbnav or tum into `value` (default auto: tum for a file name ending in .tum).
inline CLI::Option* addTrajectoryFormatOption(CLI::App* cmd, const std::string& name, std::string& value,
                                              const std::string& help) {
  return cmd->add_option(name, value, help)->check(CLI::IsMember({"auto", "irbnav", "tum"}))->capture_default_str();
}

}  // namespace irbnav::tools
