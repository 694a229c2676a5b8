// The subcommands of `topomatch`. Each adds itself to the CLI11 app and sets a
// callback; main() runs the parse and returns the exit code the callback set.
#pragma once

#include <CLI/CLI.hpp>

namespace topomatch::cli {

/// Exit code of the command that ran: 0 success, 1 refused input or failure.
int& exit_code();

void add_check_command(CLI::App& app);     // issue 2
void add_generate_command(CLI::App& app);  // issue 2
void add_describe_command(CLI::App& app);  // issue 3
void add_search_command(CLI::App& app);    // issues 4 and 5
void add_eval_command(CLI::App& app);      // issue 4
void add_ingest_command(CLI::App& app);    // issue 5
void add_models_command(CLI::App& app);    // issue 5 (models and remove)
void add_reindex_command(CLI::App& app);   // issue 5
void add_serve_command(CLI::App& app);     // issue 6

}  // namespace topomatch::cli
