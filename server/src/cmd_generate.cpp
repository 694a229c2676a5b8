#include "commands.hpp"

#include <iostream>

namespace topomatch::cli {
void add_generate_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("generate", "(not implemented yet)");
  cmd->callback([] {
    std::cerr << "topomatch generate: not implemented yet\n";
    exit_code() = 1;
  });
}
}  // namespace topomatch::cli
