#include "cli_run.hpp"
#include "ingest_fixtures.hpp"
#include "serve_support.hpp"
#include "sqlite_inspect.hpp"
#include "topomatch/storage/store.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <nlohmann/json.hpp>

using namespace topomatch::testing;
namespace st = topomatch::storage;

namespace {
}  // namespace

TEST_CASE("reindex rebuilds descriptors from stored mesh bytes when options change", "[server][reindex]") {
  TempDir dir;
  auto files = generated_meshes(dir / "meshes", 3);
  const auto db = dir / "models.db";
  REQUIRE(run_topomatch(dir, "ingest --quiet --db " + quoted(db) + " " + quoted(dir / "meshes")).exit_code == 0);
  // The meshes are gone: reindex must work from the database alone.
  std::filesystem::remove_all(dir / "meshes");

  auto same = run_topomatch(dir, "reindex --quiet --db " + quoted(db));
  INFO(same.err);
  CHECK(same.exit_code == 0);
  CHECK(ingest_lines(same.out, "skipped").size() == 3);
  CHECK(same.err.find("0 rebuilt, 3 skipped, 0 failed") != std::string::npos);

  auto bands = run_topomatch(dir, "reindex --quiet --db " + quoted(db) + " --bands 8");
  INFO(bands.err);
  CHECK(bands.exit_code == 0);
  CHECK(ingest_lines(bands.out, "rebuilt").size() == 3);
  {
    auto store = st::Store::open(db);
    REQUIRE(store);
    const auto ids = store->ids().value();
    REQUIRE(ids.size() == 3);
    for (st::ModelId id : ids) {
      auto d = store->descriptor(id);
      INFO((d ? std::string() : d.error().message));
      REQUIRE(d);
      CHECK(d->options.bands == 8);
      for (const auto& p : d->points) CHECK(p.curvature.size() == 8);
    }
  }
  auto forced = run_topomatch(dir, "reindex --quiet --force --bands 8 --db " + quoted(db));
  CHECK(ingest_lines(forced.out, "rebuilt").size() == 3);
}

TEST_CASE("reindex skips models stored without mesh bytes", "[server][reindex]") {
  TempDir dir;
  auto files = generated_meshes(dir / "meshes", 1);
  const auto db = dir / "models.db";
  REQUIRE(run_topomatch(dir, "ingest --quiet --no-keep-mesh --db " + quoted(db) + " " + quoted(files[0])).exit_code == 0);
  auto run = run_topomatch(dir, "reindex --quiet --force --db " + quoted(db));
  CHECK(run.exit_code == 0);
  const auto skipped = ingest_lines(run.out, "skipped");
  REQUIRE(skipped.size() == 1);
  CHECK(skipped[0][2].find("no stored mesh bytes") != std::string::npos);
}

TEST_CASE("after reindex --bands, search --db describes the query like the stored models", "[server][reindex]") {
  // The bands were not persisted: every query was described with 20 and
  // refused with "no stored model has that many bands".
  TempDir dir;
  auto files = generated_meshes(dir / "meshes", 4);
  const auto db = dir / "models.db";
  REQUIRE(run_topomatch(dir, "ingest --quiet --db " + quoted(db) + " " + quoted(dir / "meshes")).exit_code == 0);
  REQUIRE(run_topomatch(dir, "reindex --quiet --bands 30 --db " + quoted(db)).exit_code == 0);

  auto run = run_topomatch(dir, "search " + quoted(files[1]) + " --db " + quoted(db) + " -k 0 --json");
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const auto j = nlohmann::json::parse(run.out);
  REQUIRE(j["results"].size() == 4);
  CHECK(j["results"][0]["name"] == "shape_1.off");  // the stored query is its own best match
  CHECK(j["results"][0]["score"].get<double>() == Approx(1.0));
  for (std::size_t r = 1; r < 4; ++r) CHECK(j["results"][r - 1]["score"] >= j["results"][r]["score"]);
  CHECK(run.err.find("other options") == std::string::npos);
}

TEST_CASE("reindex rebuilds rows that do not decode, get and similar agree on such a model", "[server][reindex]") {
  TempDir dir;
  generated_meshes(dir / "meshes", 3);
  const auto db = dir / "models.db";
  REQUIRE(run_topomatch(dir, "ingest --quiet --db " + quoted(db) + " " + quoted(dir / "meshes")).exit_code == 0);
  // A ranking signature overwritten (bit rot, a bad restore, a hand edit), and
  // a topo descriptor too, whose read fails on every GET.
  exec_sql(db, "UPDATE ranking SET signature = x'00' WHERE model_id = 2");
  exec_sql(db, "UPDATE descriptors SET blob = x'00' WHERE model_id = 3 AND method = 'topo'");
  // And a mesh report that no longer decodes.
  exec_sql(db, "UPDATE models SET report = x'deadbeef' WHERE id = 1");
  {
    ServerProcess server(db, dir / "serve.log");
    const int port = server.port();
    CHECK(server.log_text().find("model 2 is left out of the index") != std::string::npos);
    CHECK(http_call(port, "GET", "/api/v1/models/2").status == 200);
    // The model exists: similar must not say otherwise, and says what to do.
    const auto similar = http_call(port, "GET", "/api/v1/models/2/similar");
    CHECK(similar.status == 409);
    const auto body = nlohmann::json::parse(similar.body);
    CHECK(body["error"]["code"] == "conflict");
    CHECK(body["error"]["message"].get<std::string>().find("reindex") != std::string::npos);
    CHECK(http_call(port, "GET", "/api/v1/models/404/similar").status == 404);
    // A server-side failure: 500, and logged at error level, not info.
    CHECK(http_call(port, "GET", "/api/v1/models/3").status == 500);
    CHECK(http_call(port, "GET", "/api/v1/models/1").status == 500);
    CHECK(server.stop() == 0);
    const std::string log = server.log_text();
    CHECK(log.find(" error GET /api/v1/models/3 500 ") != std::string::npos);
    CHECK(log.find(" info GET /api/v1/models/2 200 ") != std::string::npos);
  }

  auto run = run_topomatch(dir, "reindex --quiet --db " + quoted(db));
  INFO(run.err);
  CHECK(run.exit_code == 0);
  std::vector<std::string> rebuilt;
  for (const auto& line : ingest_lines(run.out, "rebuilt")) rebuilt.push_back(line[1]);
  std::sort(rebuilt.begin(), rebuilt.end());  // lines come in completion order
  CHECK(rebuilt == std::vector<std::string>{"1", "2", "3"});
  {
    auto store = st::Store::open(db);
    REQUIRE(store);
    for (st::ModelId id : {1, 2, 3}) {
      INFO(id);
      CHECK(store->validate(id));
    }
  }
  ServerProcess server(db, dir / "serve2.log");
  CHECK(server.log_text().find("left out of the index") == std::string::npos);
  CHECK(http_call(server.port(), "GET", "/api/v1/models/3").status == 200);
  const auto repaired = http_call(server.port(), "GET", "/api/v1/models/1");
  REQUIRE(repaired.status == 200);
  CHECK(nlohmann::json::parse(repaired.body)["mesh"]["vertices"].get<int>() > 0);
  CHECK(http_call(server.port(), "GET", "/api/v1/models/1/mesh").status == 200);
  const auto similar = http_call(server.port(), "GET", "/api/v1/models/2/similar");
  REQUIRE(similar.status == 200);
  CHECK(nlohmann::json::parse(similar.body)["results"].size() == 2);
}

TEST_CASE("spectral descriptors of format 1 are not ranked until reindex makes them current", "[server][reindex]") {
  TempDir dir;
  generated_meshes(dir / "meshes", 3);
  const auto db = dir / "models.db";
  REQUIRE(run_topomatch(dir, "ingest --quiet --db " + quoted(db) + " " + quoted(dir / "meshes")).exit_code == 0);
  const auto query = dir / "query.off";
  REQUIRE(run_topomatch(dir, "generate --limbs 4 --vertices 2000 -o " + quoted(query)).exit_code == 0);
  {
    // What an older build stored: the same descriptors, the spectral one of
    // format 1 (no affine copy).
    auto store = st::Store::open(db);
    REQUIRE(store);
    const auto ids = store->ids();
    REQUIRE(ids);
    for (const st::ModelId id : *ids) {
      auto topo = store->descriptor(id);
      auto spectral = store->spectral(id);
      INFO((topo ? std::string() : topo.error().message) << (spectral ? std::string() : spectral.error().message));
      REQUIRE(topo);
      REQUIRE(spectral);
      st::NewModel old;
      old.topo = *topo;
      old.spectral = *spectral;
      old.spectral->format_version = 1;
      old.spectral->affine_eigenvalues.clear();
      old.spectral->affine_hks_distribution.clear();
      REQUIRE(store->replace_descriptors(id, old));
    }
  }
  const auto before = run_topomatch(dir, "search --db " + quoted(db) + " " + quoted(query));
  CHECK(before.err.find("no spectral descriptor of this build's format") != std::string::npos);
  CHECK(before.err.find("run `topomatch reindex`") != std::string::npos);
  CHECK(run_topomatch(dir, "search --method paper --db " + quoted(db) + " " + quoted(query)).exit_code == 0);

  const auto run = run_topomatch(dir, "reindex --quiet --db " + quoted(db));
  INFO(run.err);
  CHECK(run.exit_code == 0);
  CHECK(ingest_lines(run.out, "rebuilt").size() == 3);
  {
    auto store = st::Store::open(db);
    REQUIRE(store);
    const auto ids = store->ids();
    REQUIRE(ids);
    for (const st::ModelId id : *ids) {
      const auto s = store->spectral(id);
      INFO((s ? std::string() : s.error().message));
      REQUIRE(s);
      CHECK(s->format_version == SpectralDescriptor::current_format_version);
      CHECK(s->affine_eigenvalues.size() == 30);
    }
  }
  const auto after = run_topomatch(dir, "search --json --db " + quoted(db) + " " + quoted(query));
  INFO(after.err);
  REQUIRE(after.exit_code == 0);
  const auto j = nlohmann::json::parse(after.out);
  REQUIRE(j.at("results").size() == 3);
  CHECK(j.at("results")[0].contains("affine"));
}
