#include "cli_run.hpp"
#include "topomatch/model/spectral_descriptor.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>

using topomatch::testing::run_topomatch;
using topomatch::testing::TempDir;

namespace {


}  // namespace

TEST_CASE("describe --json prints the points of a generated creature", "[server][describe]") {
  TempDir dir;
  const auto mesh = dir / "c.off";
  REQUIRE(run_topomatch(dir, "generate --limbs 4 --species 0 --pose 1 --vertices 3000 -o " + quoted(mesh)).exit_code == 0);
  const auto run = run_topomatch(dir, "describe --json --bands 8 --export " + quoted(dir / "p.ply") + " " + quoted(mesh));
  REQUIRE(run.exit_code == 0);
  CHECK(run.err.empty());
  const auto j = nlohmann::json::parse(run.out);
  REQUIRE(j.at("points").is_array());
  CHECK(j.at("counts").at("maximum") == 4);
  CHECK(j.at("counts").at("saddle") == 2);
  for (const auto& p : j.at("points")) {
    CHECK((p.at("kind") == "maximum" || p.at("kind") == "saddle"));
    CHECK(p.at("position").size() == 3);
    CHECK(p.at("curvature").size() == 8);
    CHECK(p.at("g_norm").get<double>() >= 0.0);
    CHECK(p.at("g_norm").get<double>() <= 1.0);
  }
  CHECK(j.at("timings_ms").contains("total"));
  // The spectral descriptor with its affine copy's spectrum and HKS quantiles.
  const auto& spectral = j.at("spectral");
  CHECK(spectral.at("format_version") == topomatch::SpectralDescriptor::current_format_version);
  CHECK(spectral.at("eigenvalues").size() == 60);
  CHECK(spectral.at("affine").at("eigenvalues").size() == 30);
  CHECK(spectral.at("affine").at("hks_distribution").at("quantiles").size() == 3);
  const std::string ply = topomatch::testing::read_file(dir / "p.ply");
  CHECK(ply.rfind("ply\nformat ascii 1.0\n", 0) == 0);
  // 4 red maxima and 2 blue saddles among the grey vertices.
  auto count = [&](const std::string& colour) {
    std::size_t n = 0;
    for (std::size_t at = ply.find(colour); at != std::string::npos; at = ply.find(colour, at + 1)) ++n;
    return n;
  };
  CHECK(count(" 230 30 30\n") == 4);
  CHECK(count(" 30 60 230\n") == 2);
}

TEST_CASE("describe --plain-lsd finds at least as many points, text mode", "[server][describe]") {
  TempDir dir;
  const auto mesh = dir / "c.off";
  REQUIRE(run_topomatch(dir, "generate --limbs 3 --vertices 2000 -o " + quoted(mesh)).exit_code == 0);
  const auto plain = run_topomatch(dir, "describe --json --plain-lsd " + quoted(mesh));
  const auto checked = run_topomatch(dir, "describe --json " + quoted(mesh));
  REQUIRE(plain.exit_code == 0);
  REQUIRE(checked.exit_code == 0);
  const auto jp = nlohmann::json::parse(plain.out), jc = nlohmann::json::parse(checked.out);
  CHECK(jp.at("options").at("depth_first_check") == false);
  CHECK(jp.at("points").size() >= jc.at("points").size());
  const auto text = run_topomatch(dir, "describe " + quoted(mesh));
  REQUIRE(text.exit_code == 0);
  CHECK(text.out.find("local maximum points") != std::string::npos);
}

TEST_CASE("describe refuses a bad file with one line and exit 1", "[server][describe]") {
  TempDir dir;
  topomatch::testing::write_file(dir / "bad.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n");
  const auto run = run_topomatch(dir, "describe " + quoted(dir / "bad.off"));
  CHECK(run.exit_code == 1);
  CHECK(std::count(run.err.begin(), run.err.end(), '\n') == 1);
  CHECK(run.err.rfind("topomatch: ", 0) == 0);
  CHECK(run.out.empty());
  const auto bands = run_topomatch(dir, "describe --bands 0 " + quoted(dir / "bad.off"));
  CHECK(bands.exit_code != 0);
}
