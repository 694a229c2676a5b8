#include "commands.hpp"

#include <iostream>

namespace topomatch::cli {
void add_search_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("search", "(not implemented yet)");
  cmd->callback([] {
    std::cerr << "topomatch search: not implemented yet\n";
    exit_code() = 1;
  });
}
}  // namespace topomatch::cli
