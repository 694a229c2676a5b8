// What `--help` tells a newcomer: numbers shown as numbers, sentences that
// end, one name for one switch across commands.
#include "cli_run.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace topomatch::testing;

TEST_CASE("help: generate's numeric options read INT, not TEXT", "[server][cli][help]") {
  TempDir dir;
  const auto help = run_topomatch(dir, "generate --help");
  REQUIRE(help.exit_code == 0);
  for (const char* option : {"--limbs INT", "--species INT", "--pose INT", "--vertices INT", "--seed INT"}) {
    INFO(option << "\n" << help.out);
    CHECK(help.out.find(option) != std::string::npos);
  }
  for (const char* option : {"--limbs TEXT", "--species TEXT", "--pose TEXT", "--vertices TEXT", "--seed TEXT"})
    CHECK(help.out.find(option) == std::string::npos);
}

TEST_CASE("help: search's targets sentence ends, reindex says --plain-lsd as describe and eval do", "[server][cli][help]") {
  TempDir dir;
  const auto search = run_topomatch(dir, "search --help");
  REQUIRE(search.exit_code == 0);
  CHECK(search.out.find("is not ranked") != std::string::npos);
  for (const char* command : {"reindex", "describe", "eval"}) {
    const auto help = run_topomatch(dir, std::string(command) + " --help");
    INFO(command << "\n" << help.out);
    REQUIRE(help.exit_code == 0);
    CHECK(help.out.find("--plain-lsd") != std::string::npos);
    CHECK(help.out.find("--no-depth-first-check") == std::string::npos);
  }
}
