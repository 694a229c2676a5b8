#include "cli_run.hpp"
#include "ingest_fixtures.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

using namespace topomatch::testing;

namespace {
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
  CHECK(j["options"]["expand"] == true);
  for (const auto& r : j["results"]) {
    CHECK(r["direct"].get<double>() > 0.0);
    CHECK(r["direct"].get<double>() <= 1.0);
  }

  // Without expansion each score is the query's own (the direct score).
  auto alone = run_topomatch(dir, "search " + quoted(files[2]) + " --db " + quoted(db) + " -k 0 --json --no-expansion --no-diffusion");
  REQUIRE(alone.exit_code == 0);
  const auto ja = nlohmann::json::parse(alone.out);
  CHECK(ja["options"]["expand"] == false);
  REQUIRE(ja["results"].size() == 5);
  for (const auto& r : ja["results"]) CHECK(r["score"].get<double>() == r["direct"].get<double>());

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

TEST_CASE("search --db applies the read limits and refuses target files", "[server][search_db]") {
  TempDir dir;
  auto files = generated_meshes(dir / "meshes", 2);
  const auto db = dir / "models.db";
  REQUIRE(run_topomatch(dir, "ingest --quiet --db " + quoted(db) + " " + quoted(dir / "meshes")).exit_code == 0);

  // The query has 600 vertices: a limit of 100 must refuse it, as without --db.
  auto limited = run_topomatch(dir, "search " + quoted(files[0]) + " --db " + quoted(db) + " --max-vertices 100");
  CHECK(limited.exit_code == 1);
  CHECK(limited.err.find("mesh_too_large") != std::string::npos);
  auto small = run_topomatch(dir, "search " + quoted(files[0]) + " --db " + quoted(db) + " --max-bytes 10");
  CHECK(small.exit_code == 1);
  CHECK(small.err.find("input_too_large") != std::string::npos);

  auto both = run_topomatch(dir, "search " + quoted(files[0]) + " " + quoted(files[1]) + " --db " + quoted(db));
  CHECK(both.exit_code == 1);
  CHECK(both.out.empty());
  CHECK(both.err == "topomatch: search: bad_parameter: give target files or --db, not both\n");
}
