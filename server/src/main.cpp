// topomatch: retrieval of deformable 3D models (Tam, Lau & Ngo, CGI 2004).
#include "commands.hpp"

#include <exception>
#include <iostream>

namespace topomatch::cli {
int& exit_code() {
  static int code = 0;
  return code;
}
}  // namespace topomatch::cli

int main(int argc, char** argv) {
  namespace cli = topomatch::cli;
  CLI::App app{"topomatch: find the same 3D object in another pose"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "topomatch 0.1.0");
  cli::add_check_command(app);
  cli::add_generate_command(app);
  cli::add_describe_command(app);
  cli::add_search_command(app);
  cli::add_eval_command(app);
  cli::add_ingest_command(app);
  cli::add_models_command(app);
  cli::add_reindex_command(app);
  cli::add_serve_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "topomatch: internal error: " << e.what() << "\n";
    return 2;
  }
  return cli::exit_code();
}
