// docs/demo.sh, the curl walkthrough, run against a real server on loopback:
// it must pass step by step, and it must fail when the server is not there.
#include "serve_support.hpp"

#include <cstdlib>
#include <string>

using namespace topomatch;
using namespace topomatch::testing;

namespace {

int run_shell(const std::string& command) {
  int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool have(const char* tool) { return run_shell(std::string("command -v ") + tool + " >/dev/null 2>&1") == 0; }

}  // namespace

TEST_CASE("docs/demo.sh passes against a running server and fails without one", "[server][demo]") {
  if (!have("curl") || !have("jq")) {
    WARN("SKIPPED: docs/demo.sh needs curl and jq (make setup installs them)");
    return;
  }
  TempDir dir;
  const auto bin = topomatch_binary().string();
  write_file(dir / "creature-a.off", generated_off(ShapeKind::creature, 0, 1500, 4));
  write_file(dir / "creature-b.off", generated_off(ShapeKind::creature, 1, 1500, 4));
  write_file(dir / "torus.off", generated_off(ShapeKind::torus, 0, 1500));
  const auto db = dir / "demo.db";
  REQUIRE(run_shell(bin + " ingest --quiet --db " + db.string() + " " + (dir / "creature-a.off").string() + " " +
                    (dir / "creature-b.off").string() + " " + (dir / "torus.off").string() + " > /dev/null 2>&1") == 0);
  write_file(dir / "token", "demo-test-token");

  const std::string script = (source_dir() / "docs" / "demo.sh").string();
  const std::string query = (dir / "creature-b.off").string();
  {
    ServerProcess server(db, dir / "server.log", {"--admin-token-file", (dir / "token").string()});
    const std::string base = "http://127.0.0.1:" + std::to_string(server.port());
    const std::string out = (dir / "demo.out").string();
    int code = run_shell("bash " + script + " " + base + " " + (dir / "token").string() + " " + query + " > " + out +
                         " 2>&1");
    INFO(read_file(out));
    REQUIRE(code == 0);
    std::string text = read_file(out);
    CHECK(text.find("all steps passed") != std::string::npos);
    CHECK(text.find("creature-b") != std::string::npos);  // the query itself ranks among the results
    CHECK(text.find("HTTP 4") != std::string::npos);      // the error step showed a 4xx

    // The walkthrough deletes what it ingested: the collection is as it was.
    auto health = http_call(server.port(), "GET", "/api/v1/healthz");
    REQUIRE(health.status == 200);
    CHECK(health.body.find("\"models\":3") != std::string::npos);
    CHECK(server.stop() == 0);
  }
  // With the server gone every call fails, and so must the script.
  CHECK(run_shell("bash " + script + " http://127.0.0.1:9 " + (dir / "token").string() + " " + query +
                  " > /dev/null 2>&1") != 0);
}
