#include "commands.hpp"

#include <iostream>

namespace topomatch::cli {
void add_eval_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("eval", "(not implemented yet)");
  cmd->callback([] {
    std::cerr << "topomatch eval: not implemented yet\n";
    exit_code() = 1;
  });
}
}  // namespace topomatch::cli
