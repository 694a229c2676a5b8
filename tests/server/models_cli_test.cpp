#include "cli_run.hpp"
#include "ingest_fixtures.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>

using namespace topomatch::testing;

namespace {
}  // namespace

TEST_CASE("models lists, filters and pages and remove deletes by id", "[server][models]") {
  TempDir dir;
  generated_meshes(dir / "meshes", 4);
  write_file(dir / "labels.csv", "file,class\nmeshes/shape_0.off,egg\nmeshes/shape_2.off,egg\n");
  const auto db = dir / "models.db";
  REQUIRE(run_topomatch(dir, "ingest --quiet --db " + quoted(db) + " --labels " + quoted(dir / "labels.csv") + " " +
                                 quoted(dir / "meshes"))
              .exit_code == 0);

  auto all = run_topomatch(dir, "models --db " + quoted(db) + " --json");
  INFO(all.err);
  REQUIRE(all.exit_code == 0);
  const auto j = nlohmann::json::parse(all.out);
  CHECK(j["total"] == 4);
  REQUIRE(j["models"].size() == 4);
  // Ids follow commit order, which parallel extraction makes arbitrary.
  for (const auto& m : j["models"]) {
    const std::string name = m["name"];
    if (name == "shape_0.off" || name == "shape_2.off") CHECK(m["label"] == "egg");
    else CHECK(m["label"].is_null());
    CHECK(m["sha256"].get<std::string>().size() == 64);
    CHECK(m["has_mesh"] == true);
  }
  CHECK(j["models"][0]["id"] < j["models"][1]["id"]);

  auto eggs = nlohmann::json::parse(run_topomatch(dir, "models --db " + quoted(db) + " --json --label egg").out);
  CHECK(eggs["total"] == 2);
  CHECK(eggs["models"].size() == 2);
  auto page = nlohmann::json::parse(run_topomatch(dir, "models --db " + quoted(db) + " --json --offset 1 --limit 2").out);
  REQUIRE(page["models"].size() == 2);
  CHECK(page["models"][0]["id"] == j["models"][1]["id"]);
  CHECK(page["models"][1]["id"] == j["models"][2]["id"]);

  auto table = run_topomatch(dir, "models --db " + quoted(db));
  REQUIRE(table.exit_code == 0);
  CHECK(table.out.find("shape_3.off") != std::string::npos);
  CHECK(table.err.find("4 of 4 models") != std::string::npos);

  const int id = j["models"][1]["id"];
  auto removed = run_topomatch(dir, "remove --db " + quoted(db) + " " + std::to_string(id));
  INFO(removed.err);
  CHECK(removed.exit_code == 0);
  CHECK(removed.out == "removed\t" + std::to_string(id) + "\n");
  auto after = nlohmann::json::parse(run_topomatch(dir, "models --db " + quoted(db) + " --json").out);
  CHECK(after["total"] == 3);

  auto again = run_topomatch(dir, "remove --db " + quoted(db) + " " + std::to_string(id));
  CHECK(again.exit_code == 1);
  CHECK(again.err.find("not_found") != std::string::npos);

  auto no_db = run_topomatch(dir, "models --db " + quoted(dir / "missing.db"));
  CHECK(no_db.exit_code == 1);
  CHECK_FALSE(std::filesystem::exists(dir / "missing.db"));  // listing never creates a database
}

TEST_CASE("JSON output of models and search survives names that are not UTF-8", "[server][models]") {
  // Stored names and file paths are bytes: the strict JSON dump threw on them.
  TempDir dir;
  auto files = generated_meshes(dir / "meshes", 2);
  std::filesystem::rename(files[1], dir / "meshes" / "odd\xff.off");
  const auto db = dir / "models.db";
  REQUIRE(run_topomatch(dir, "ingest --quiet --db " + quoted(db) + " " + quoted(dir / "meshes")).exit_code == 0);
  const std::string replaced = "odd\xef\xbf\xbd.off";  // U+FFFD in place of the bad byte

  const auto has_name = [&](const nlohmann::json& list, const char* field) {
    for (const auto& m : list) {
      const std::string name = m[field];
      if (name.find(replaced) != std::string::npos) return true;
    }
    return false;
  };
  auto models = run_topomatch(dir, "models --db " + quoted(db) + " --json");
  INFO(models.err);
  REQUIRE(models.exit_code == 0);
  CHECK(has_name(nlohmann::json::parse(models.out)["models"], "name"));

  auto by_db = run_topomatch(dir, "search " + quoted(files[0]) + " --db " + quoted(db) + " -k 0 --json");
  INFO(by_db.err);
  REQUIRE(by_db.exit_code == 0);
  CHECK(has_name(nlohmann::json::parse(by_db.out)["results"], "name"));

  auto by_files = run_topomatch(dir, "search " + quoted(files[0]) + " " + quoted(dir / "meshes") + " -k 0 --json");
  INFO(by_files.err);
  REQUIRE(by_files.exit_code == 0);
  CHECK(has_name(nlohmann::json::parse(by_files.out)["results"], "file"));
}

TEST_CASE("models escapes control characters in names and labels", "[server][models]") {
  TempDir dir;
  const auto files = generated_meshes(dir / "meshes", 1);
  // A name that would clear the screen, return to the line start and overwrite it.
  const std::string evil = "evil\x1b[2J\rok\\\x7f\xc2\x9b" ".off";
  std::filesystem::rename(files[0], dir / "meshes" / evil);
  const auto db = dir / "models.db";
  auto ingest = run_topomatch(dir, "ingest --quiet --db " + quoted(db) + " " + quoted(dir / "meshes"));
  INFO(ingest.err);
  REQUIRE(ingest.exit_code == 0);
  auto table = run_topomatch(dir, "models --db " + quoted(db));
  REQUIRE(table.exit_code == 0);
  CHECK(table.out.find('\x1b') == std::string::npos);
  CHECK(table.out.find('\r') == std::string::npos);
  CHECK(table.out.find('\x7f') == std::string::npos);
  CHECK(table.out.find("\xc2\x9b") == std::string::npos);
  CHECK(table.out.find("evil\\x1b[2J\\x0dok\\\\\\x7f\\u009b.off") != std::string::npos);
  // Two lines: the header and the one model.
  CHECK(std::count(table.out.begin(), table.out.end(), '\n') == 2);
}

TEST_CASE("serve refuses a missing database unless --create, and creates nothing on refusal", "[server][serve]") {
  TempDir dir;
  const auto db = dir / "typo.db";
  const auto refused = run_topomatch(dir, "serve --db " + quoted(db) + " --port 0");
  CHECK(refused.exit_code == 1);
  CHECK(refused.err.find("no database at") != std::string::npos);
  CHECK(refused.err.find("--create") != std::string::npos);
  // Nor the database, nor its reserve, prefilter or meta files.
  for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
    CHECK_FALSE(entry.path().filename().string().starts_with("typo.db"));
}
