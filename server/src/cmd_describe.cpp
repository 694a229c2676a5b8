#include "commands.hpp"

#include <iostream>

namespace topomatch::cli {
void add_describe_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("describe", "(not implemented yet)");
  cmd->callback([] {
    std::cerr << "topomatch describe: not implemented yet\n";
    exit_code() = 1;
  });
}
}  // namespace topomatch::cli
