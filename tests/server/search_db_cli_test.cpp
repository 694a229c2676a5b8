#include "cli_run.hpp"
#include "ingest_fixtures.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

using namespace topomatch::testing;

namespace {
std::string quoted(const std::filesystem::path& p) { return "'" + p.string() + "'"; }
}  // namespace

TEST_CASE("search --db ranks the stored models", "[server][search_db]") {
  TempDir dir;
  auto files = generated_meshes(dir / "meshes", 5);
  const auto db = dir / "models.db";
  REQUIRE(run_topomatch(dir, "ingest --quiet --db " + quoted(db) + " " + quoted(dir / "meshes")).exit_code == 0);

  auto run = run_topomatch(dir, "search " + quoted(files[2]) + " --db " + quoted(db) + " -k 3 --json");
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const auto j = nlohmann::json::parse(run.out);
  CHECK(j["models"] == 5);
  REQUIRE(j["results"].size() == 3);
  // The query is stored: it is its own best match.
  CHECK(j["results"][0]["name"] == "shape_2.off");
  CHECK(j["results"][0]["score"].get<double>() == Approx(1.0));
  CHECK(j["results"][0]["score"] >= j["results"][1]["score"]);

  auto d2 = run_topomatch(dir, "search " + quoted(files[2]) + " --db " + quoted(db) + " --method d2 -k 0 --json");
  REQUIRE(d2.exit_code == 0);
  const auto j2 = nlohmann::json::parse(d2.out);
  CHECK(j2["results"].size() == 5);
  CHECK(j2["results"][0]["name"] == "shape_2.off");

  auto table = run_topomatch(dir, "search " + quoted(files[2]) + " --db " + quoted(db));
  REQUIRE(table.exit_code == 0);
  CHECK(table.out.find("shape_2.off") != std::string::npos);

  auto missing = run_topomatch(dir, "search " + quoted(files[2]) + " --db " + quoted(dir / "none.db"));
  CHECK(missing.exit_code == 1);
  CHECK_FALSE(std::filesystem::exists(dir / "none.db"));
  auto neither = run_topomatch(dir, "search " + quoted(files[2]));
  CHECK(neither.exit_code == 1);
}
