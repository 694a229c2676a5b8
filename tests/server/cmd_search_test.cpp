#include "cli_run.hpp"

#include "topomatch/shapes.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

using namespace topomatch;
using topomatch::testing::run_topomatch;
using topomatch::testing::TempDir;

TEST_CASE("search ranks a folder of files, the query's own file first", "[server][search]") {
  TempDir dir;
  std::filesystem::create_directories(dir / "models");
  for (int i = 0; i < 4; ++i) {
    ShapeOptions o;
    o.kind = i < 2 ? ShapeKind::creature : ShapeKind::torus;
    o.pose = i;
    o.target_vertices = 700;
    std::string name = "m";  // appended: GCC 12 warns falsely (-Wrestrict) on "m" + to_string(i)
    name += std::to_string(i);
    name += ".off";
    REQUIRE(write_generated_shape(o, dir / "models" / name));
  }
  // A refused file in the folder is reported and left out, not fatal.
  topomatch::testing::write_file(dir / "models" / "broken.off", "OFF\n3 1 0\n0 0 0\n");
  const std::string query = (dir / "models" / "m1.off").string();
  const auto run = run_topomatch(dir, "search '" + query + "' '" + (dir / "models").string() + "' -k 3 --json");
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const auto j = nlohmann::json::parse(run.out);
  REQUIRE(j.at("method") == "topo");
  REQUIRE(j.at("options").at("k") == 3);
  const auto& results = j.at("results");
  REQUIRE(results.size() == 3);
  REQUIRE(results[0].at("file") == query);
  REQUIRE(results[0].at("score").get<double>() == Approx(1.0));
  REQUIRE(results[0].at("rank") == 1);
  for (std::size_t i = 1; i < results.size(); ++i)
    REQUIRE(results[i - 1].at("score").get<double>() >= results[i].at("score").get<double>());
  REQUIRE(j.at("skipped").size() == 1);
  REQUIRE(j["skipped"][0].at("file").get<std::string>().find("broken.off") != std::string::npos);
  REQUIRE(run.err.find("skipped") != std::string::npos);

  const auto d2 = run_topomatch(dir, "search '" + query + "' '" + (dir / "models").string() + "' --method d2 -k 0");
  REQUIRE(d2.exit_code == 0);
  REQUIRE(d2.out.find("rank  score") == 0);
  REQUIRE(d2.out.find("m3.off") != std::string::npos);
}

TEST_CASE("search refuses an unreadable query with its error code", "[server][search]") {
  TempDir dir;
  topomatch::testing::write_file(dir / "q.off", "");
  const auto run = run_topomatch(dir, "search '" + (dir / "q.off").string() + "' '" + dir.path().string() + "'");
  REQUIRE(run.exit_code == 1);
  REQUIRE(run.err.find("empty_input") != std::string::npos);
  const auto missing = run_topomatch(dir, "search '" + (dir / "q.off").string() + "' '" + (dir / "nope").string() + "'");
  REQUIRE(missing.exit_code == 1);
  REQUIRE(missing.err.find("io_error") != std::string::npos);
}
