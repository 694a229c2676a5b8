#include "commands.hpp"

#include <iostream>

namespace topomatch::cli {
void add_ingest_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("ingest", "(not implemented yet)");
  cmd->callback([] {
    std::cerr << "topomatch ingest: not implemented yet\n";
    exit_code() = 1;
  });
}
}  // namespace topomatch::cli
