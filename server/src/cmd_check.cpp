#include "commands.hpp"

#include <iostream>

namespace topomatch::cli {
void add_check_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("check", "(not implemented yet)");
  cmd->callback([] {
    std::cerr << "topomatch check: not implemented yet\n";
    exit_code() = 1;
  });
}
}  // namespace topomatch::cli
