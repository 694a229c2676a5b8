#include "commands.hpp"

#include <iostream>

namespace topomatch::cli {
void add_serve_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("serve", "(not implemented yet)");
  cmd->callback([] {
    std::cerr << "topomatch serve: not implemented yet\n";
    exit_code() = 1;
  });
}
}  // namespace topomatch::cli
