#include "topomatch/api/json_model_summary.hpp"

#include <catch2/catch.hpp>

using namespace topomatch;

TEST_CASE("summary_json names every field of a model row", "[api][json_model_summary]") {
  storage::ModelSummary m;
  m.id = 12;
  m.name = "cat\xff.off";  // stored names are file-name bytes
  m.format = MeshFormat::ply;
  m.sha256 = std::string(64, 'a');
  m.vertices = 5000;
  m.faces = 9996;
  m.created = "2026-12-14T17:30:00.123Z";
  m.has_mesh = true;
  auto j = api::summary_json(m);
  CHECK(j["id"] == 12);
  CHECK(j["label"].is_null());
  CHECK(j["format"] == "ply");
  CHECK(j["sha256"] == m.sha256);
  CHECK(j["vertices"] == 5000);
  CHECK(j["faces"] == 9996);
  CHECK(j["created"] == m.created);
  CHECK(j["has_mesh"] == true);
  CHECK(j.size() == 9);
  // What the CLI and the API print: the bad byte replaced, no throw.
  const std::string text = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  CHECK(text.find("cat\xef\xbf\xbd.off") != std::string::npos);

  m.label = "cat";
  CHECK(api::summary_json(m)["label"] == "cat");
}
