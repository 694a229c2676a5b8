#include "cli_run.hpp"

#include "topomatch/shapes/generate_shape.hpp"
#include "topomatch/shapes/write_generated_shape.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <sstream>

#include <regex>

using namespace topomatch;
using topomatch::testing::run_topomatch;
using topomatch::testing::TempDir;

namespace {

/// Two creature families in three poses each, small enough to extract fast.
void write_collection(const TempDir& dir) {
  std::string labels = "file,class,pose\n";
  for (int family = 0; family < 2; ++family) {
    for (int pose = 0; pose < 3; ++pose) {
      ShapeOptions o;
      o.kind = ShapeKind::creature;
      o.limbs = family == 0 ? 4 : 6;
      o.species = family;
      o.pose = pose;
      o.target_vertices = 800;
      // Appending, not operator+ on temporaries: GCC 12 warns falsely (-Wrestrict) on the latter.
      std::string name = "f";
      name += std::to_string(family);
      name += '_';
      name += std::to_string(pose);
      name += ".off";
      REQUIRE(write_generated_shape(o, dir / name));
      labels += name + "," + (family == 0 ? "four" : "six") + "," + std::to_string(pose) + "\n";
    }
  }
  topomatch::testing::write_file(dir / "labels.csv", labels);
}

}  // namespace

TEST_CASE("eval writes metrics for every method and reuses its cache", "[server][eval]") {
  TempDir dir;
  write_collection(dir);
  const std::string common = "eval '" + dir.path().string() + "' --labels '" + (dir / "labels.csv").string() +
                             "' --cache '" + (dir / "cache").string() + "' --out '" + (dir / "out").string() + "'";
  const auto first = run_topomatch(dir, common);
  INFO(first.err);
  REQUIRE(first.exit_code == 0);
  REQUIRE(first.err.find("6 models (0 from the cache") != std::string::npos);
  // Seconds to a tenth, the cache's place and size said, the table's columns in line.
  CHECK(std::regex_search(first.err, std::regex("extracted in [0-9]+\\.[0-9] s\\)")));
  CHECK(first.err.find("cache " + (dir / "cache").string() + ": 24 files") != std::string::npos);
  {
    std::istringstream table(first.out);
    std::string header, row;
    std::getline(table, header);
    CHECK(header.rfind("method", 0) == 0);
    int rows = 0;
    for (; std::getline(table, row); ++rows) CHECK(row.size() == header.size());
    CHECK(rows == 4);
  }

  const auto j = nlohmann::json::parse(topomatch::testing::read_file(dir / "out" / "metrics.json"));
  REQUIRE(j.at("dataset").at("models") == 6);
  REQUIRE(j.at("dataset").at("classes").at("four") == 3);
  for (const char* method : {"spectral", "paper", "shapedna", "d2"}) {
    const auto& m = j.at("methods").at(method);
    for (const char* key : {"nn", "ft", "st", "e", "dcg", "map", "p_at_r1"}) {
      const double x = m.at(key);
      REQUIRE(x >= 0.0);
      REQUIRE(x <= 1.0);
    }
    REQUIRE(m.at("pr").size() == 21);
    REQUIRE(m.at("per_class").contains("six"));
    // With 2 relevant of 5, precision at recall 1 is at least 2/5.
    REQUIRE(m.at("p_at_r1").get<double>() >= 0.4 - 1e-9);
  }
  const std::string csv = topomatch::testing::read_file(dir / "out" / "metrics.csv");
  REQUIRE(csv.rfind("method,class,nn,ft,st,e,dcg,map,p_at_r1\nspectral,all,", 0) == 0);
  REQUIRE(j.at("methods").at("spectral").at("calibration").at("tau").get<double>() > 0.0);
  REQUIRE(csv.find("\nd2,six,") != std::string::npos);
  const std::string svg = topomatch::testing::read_file(dir / "out" / "pr.svg");
  REQUIRE(svg.rfind("<svg", 0) == 0);
  REQUIRE(svg.find(">Recall<") != std::string::npos);
  REQUIRE(svg.find(">Precision<") != std::string::npos);
  REQUIRE(svg.find("rotate(") == std::string::npos);  // some renderers drop rotated text
  // A labels file named labels.csv leaves the title to the data folder's name.
  CHECK(svg.find(">" + dir.path().filename().string() + " (") != std::string::npos);
  CHECK(svg.find(">labels (") == std::string::npos);
  REQUIRE(svg.find("<polyline") != std::string::npos);
  // Every curve has its own dashes, and the legend lies below the plot's frame (y 50..450).
  for (const char* dash : {"stroke-dasharray=\"none\"", "stroke-dasharray=\"7 4\"", "stroke-dasharray=\"2 3\""})
    CHECK(svg.find(dash) != std::string::npos);
  const auto legend = svg.find("spectral (NN ");
  REQUIRE(legend != std::string::npos);
  const auto y_at = svg.rfind(" y=\"", legend);
  REQUIRE(y_at != std::string::npos);
  CHECK(std::stod(svg.substr(y_at + 4)) > 450.0);

  // Other weights: everything comes from the cache, and only the paper method's numbers may move.
  const auto second = run_topomatch(dir, common + " --wt 0.2 --ws 0.8 --method d2");
  INFO(second.err);
  REQUIRE(second.exit_code == 0);
  REQUIRE(second.err.find("6 models (6 from the cache, 0 extracted") != std::string::npos);
  const auto j2 = nlohmann::json::parse(topomatch::testing::read_file(dir / "out" / "metrics.json"));
  REQUIRE_FALSE(j2.at("methods").contains("paper"));
  REQUIRE_FALSE(j2.at("methods").contains("spectral"));
  REQUIRE(j2.at("methods").at("d2").at("map") == j.at("methods").at("d2").at("map"));
  REQUIRE(j2.at("options").at("ws") == 0.8);
}

TEST_CASE("eval ranks the spectral method with constants measured here, read from another run, or by chosen terms",
          "[server][eval]") {
  TempDir dir;
  write_collection(dir);
  const std::string common = "eval '" + dir.path().string() + "' --labels '" + (dir / "labels.csv").string() +
                             "' --cache '" + (dir / "cache").string() + "' --method spectral";
  const auto metrics = [&](const char* out) {
    return nlohmann::json::parse(topomatch::testing::read_file(dir / out / "metrics.json")).at("methods").at("spectral");
  };
  auto run = run_topomatch(dir, common + " --calibrate --out '" + (dir / "here").string() + "'");
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const auto here = metrics("here");
  for (const char* term : {"spectrum", "shapedna", "hks", "points"})
    REQUIRE(here.at("ranked_with").at("constants").at(term) == here.at("calibration").at("medians").at(term));
  REQUIRE(here.at("ranked_with").at("tau") == here.at("calibration").at("tau"));

  // The constants of that run, given to a run that does not calibrate.
  run = run_topomatch(dir, common + " --calibration '" + (dir / "here" / "metrics.json").string() + "' --out '" +
                               (dir / "given").string() + "'");
  REQUIRE(run.exit_code == 0);
  const auto given = metrics("given");
  REQUIRE(given.at("ranked_with") == here.at("ranked_with"));
  REQUIRE(given.at("map") == here.at("map"));

  run = run_topomatch(dir, common + " --spectral-terms points,hks --out '" + (dir / "terms").string() + "'");
  REQUIRE(run.exit_code == 0);
  const auto weights = metrics("terms").at("ranked_with").at("weights");
  REQUIRE(weights.at("points") == 1.0);
  REQUIRE(weights.at("hks") == 1.0);
  REQUIRE(weights.at("spectrum") == 0.0);

  // Query expansion is on unless --no-expansion; either way the run says which.
  REQUIRE(here.at("ranked_with").at("expand") == true);
  run = run_topomatch(dir, common + " --calibrate --no-expansion --out '" + (dir / "alone").string() + "'");
  REQUIRE(run.exit_code == 0);
  const auto alone = metrics("alone");
  REQUIRE(alone.at("ranked_with").at("expand") == false);
  REQUIRE(alone.at("within_class_similarity") != here.at("within_class_similarity"));

  // A file that is not a metrics.json, and an unknown term, are refused.
  topomatch::testing::write_file(dir / "not.json", "{\"methods\": {}}");
  run = run_topomatch(dir, common + " --calibration '" + (dir / "not.json").string() + "'");
  REQUIRE(run.exit_code != 0);
  REQUIRE(run.err.find("no methods.spectral.calibration") != std::string::npos);
  run = run_topomatch(dir, common + " --spectral-terms curvature");
  REQUIRE(run.exit_code != 0);
}

TEST_CASE("eval refuses bad labels and skips unreadable models", "[server][eval]") {
  TempDir dir;
  topomatch::testing::write_file(dir / "nolabel.csv", "file,pose\na.off,1\n");
  auto run = run_topomatch(dir, "eval '" + dir.path().string() + "' --labels '" + (dir / "nolabel.csv").string() + "'");
  REQUIRE(run.exit_code == 1);
  REQUIRE(run.err.find("parse_error") != std::string::npos);
  REQUIRE(run.err.find("no `class` column") != std::string::npos);

  topomatch::testing::write_file(dir / "junk.off", "this is not a mesh");
  topomatch::testing::write_file(dir / "labels.csv", "file,class\njunk.off,a\nmissing.off,a\n");
  run = run_topomatch(dir, "eval '" + dir.path().string() + "' --no-cache --labels '" + (dir / "labels.csv").string() +
                               "' --out '" + (dir / "out").string() + "'");
  REQUIRE(run.exit_code == 1);
  REQUIRE(run.err.find("skipped") != std::string::npos);
  REQUIRE(run.err.find("junk.off") != std::string::npos);
  REQUIRE(run.err.find("io_error") != std::string::npos);  // missing.off
  REQUIRE(run.err.find("fewer than two usable models") != std::string::npos);
}

TEST_CASE("eval passes the extraction thresholds to the descriptor and keys its cache by them", "[server][eval]") {
  TempDir dir;
  write_collection(dir);
  const std::string common = "eval '" + dir.path().string() + "' --labels '" + (dir / "labels.csv").string() +
                             "' --method topo --cache '" + (dir / "cache").string() + "' --out '" + (dir / "out").string() + "'";
  auto metrics = [&] { return nlohmann::json::parse(topomatch::testing::read_file(dir / "out" / "metrics.json")); };
  const auto base = run_topomatch(dir, common);
  INFO(base.err);
  REQUIRE(base.exit_code == 0);
  const auto j = metrics();
  const double points = j.at("extraction").at("mean_points");
  REQUIRE(j.at("descriptor_options").at("depth_first_check") == true);
  REQUIRE(j.at("descriptor_options").at("min_branch_length") == 0.05);

  // Plain LSD keeps the noise the depth-first check folds away: more points, none from the default's cache.
  const auto plain = run_topomatch(dir, common + " --plain-lsd");
  INFO(plain.err);
  REQUIRE(plain.exit_code == 0);
  REQUIRE(plain.err.find("6 models (0 from the cache") != std::string::npos);
  const auto jp = metrics();
  REQUIRE(jp.at("descriptor_options").at("depth_first_check") == false);
  REQUIRE(jp.at("extraction").at("mean_points").get<double>() > points);

  // A protrusion must reach 60% of the diameter beyond its saddle: only the two diameter ends are left.
  const auto strict = run_topomatch(dir, common + " --min-branch-length 0.6 --min-branch-area 0.002 --bands 8");
  INFO(strict.err);
  REQUIRE(strict.exit_code == 0);
  REQUIRE(strict.err.find("6 models (0 from the cache") != std::string::npos);
  const auto js = metrics();
  REQUIRE(js.at("descriptor_options").at("bands") == 8);
  REQUIRE(js.at("descriptor_options").at("min_branch_area") == 0.002);
  REQUIRE(js.at("extraction").at("mean_points").get<double>() < points);
  REQUIRE(js.at("extraction").at("mean_saddles") == 0.0);

  // The default thresholds again: all six come from the first run's entries.
  const auto again = run_topomatch(dir, common);
  REQUIRE(again.err.find("6 models (6 from the cache") != std::string::npos);
  REQUIRE(metrics().at("extraction").at("mean_points") == points);
}
