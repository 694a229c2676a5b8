// Every endpoint and every error of docs/api.md through handle_request, with
// an in-memory store and generated meshes: no sockets.
#include "topomatch/api/service.hpp"

#include "topomatch/shapes/generate_shape.hpp"
#include "topomatch/mesh/write_mesh.hpp"

#include "test_support.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <sqlite3.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <set>
#include <thread>

using namespace topomatch;
using namespace topomatch::api;
using json = nlohmann::json;

namespace {

/// Small generated meshes, made once per test run (extraction is the slow part).
const std::string& mesh_off(ShapeKind kind, int pose = 0, int limbs = 4) {
  static std::map<std::tuple<int, int, int>, std::string> cache;
  auto key = std::make_tuple(static_cast<int>(kind), pose, limbs);
  auto it = cache.find(key);
  if (it == cache.end()) {
    ShapeOptions options;
    options.kind = kind;
    options.pose = pose;
    options.limbs = limbs;
    options.target_vertices = 800;
    auto shape = generate_shape(options);
    REQUIRE(shape);
    it = cache.emplace(key, mesh_bytes(shape->mesh, MeshFormat::off)).first;
  }
  return it->second;
}

index::IndexOptions diffusing() {
  index::IndexOptions o;
  o.diffusion = DiffusionOptions{};
  return o;
}

struct Fixture {
  index::Index index;
  Service service;

  explicit Fixture(ServiceOptions options = with_token(), const index::IndexOptions& index_options = diffusing())
      : index(*index::Index::open(":memory:", index_options)), service(index, std::move(options)) {}

  static ServiceOptions with_token() {
    ServiceOptions options;
    options.admin_token = "tok";
    return options;
  }

  Response call(std::string method, std::string target, std::string body = {},
                std::vector<Header> headers = {}) {
    Request request{std::move(method), std::move(target), std::move(headers), std::move(body)};
    return service.handle_request(request);
  }

  Response admin(std::string method, std::string target, std::string body = {}, std::vector<Header> headers = {}) {
    headers.push_back({"Authorization", "Bearer tok"});
    return call(std::move(method), std::move(target), std::move(body), std::move(headers));
  }

  std::int64_t ingest(const std::string& bytes, const std::string& name, const std::string& label) {
    auto response = admin("POST", "/api/v1/admin/models?name=" + name + "&label=" + label, bytes);
    INFO(response.body);
    REQUIRE(response.status == 201);
    return json::parse(response.body)["id"].get<std::int64_t>();
  }
};

std::string error_code(const Response& response) {
  auto body = json::parse(response.body, nullptr, false);
  if (body.is_discarded() || !body.contains("error")) return "(no error: " + response.body.substr(0, 200) + ")";
  return body["error"]["code"].get<std::string>();
}

std::string multipart(const std::string& field, const std::string& filename, const std::string& bytes) {
  return "--BOUNDARY\r\nContent-Disposition: form-data; name=\"" + field + "\"; filename=\"" + filename +
         "\"\r\nContent-Type: application/octet-stream\r\n\r\n" + bytes + "\r\n--BOUNDARY--\r\n";
}
const Header multipart_type{"Content-Type", "multipart/form-data; boundary=BOUNDARY"};

}  // namespace

TEST_CASE("healthz and metrics answer on an empty store", "[api][service]") {
  Fixture f;
  auto health = f.call("GET", "/api/v1/healthz");
  REQUIRE(health.status == 200);
  CHECK(json::parse(health.body) == json{{"status", "ok"}, {"models", 0}});
  auto metrics = f.call("GET", "/api/v1/metrics");
  REQUIRE(metrics.status == 200);
  CHECK(metrics.content_type.starts_with("text/plain; version=0.0.4"));
  CHECK(metrics.body.find("topomatch_models_stored 0\n") != std::string::npos);
}

TEST_CASE("routing errors: 404, 405 with Allow, 400 for a bad target", "[api][service]") {
  Fixture f;
  auto missing = f.call("GET", "/api/v1/nope");
  CHECK(missing.status == 404);
  CHECK(error_code(missing) == "not_found");
  auto wrong = f.call("DELETE", "/api/v1/search");
  CHECK(wrong.status == 405);
  CHECK(error_code(wrong) == "method_not_allowed");
  CHECK(wrong.header("Allow") == "POST");
  auto bad = f.call("GET", "/api/v1/models?limit=%zz");
  CHECK(bad.status == 400);
  CHECK(error_code(bad) == "bad_parameter");
  auto unknown = f.call("GET", "/api/v1/healthz?verbose=1");
  CHECK(unknown.status == 400);
  CHECK(json::parse(unknown.body)["error"]["message"].get<std::string>().find("'verbose'") != std::string::npos);
}

TEST_CASE("admin endpoints: 401 without token, 403 wrong or disabled", "[api][service]") {
  Fixture f;
  const std::string& torus = mesh_off(ShapeKind::torus);
  auto none = f.call("POST", "/api/v1/admin/models", torus);
  CHECK(none.status == 401);
  CHECK(error_code(none) == "unauthorized");
  CHECK(none.header("WWW-Authenticate") == "Bearer");
  auto wrong = f.call("POST", "/api/v1/admin/models", torus, {{"Authorization", "Bearer nope"}});
  CHECK(wrong.status == 403);
  CHECK(error_code(wrong) == "forbidden");
  auto remove = f.call("DELETE", "/api/v1/admin/models/1", "", {{"Authorization", "Bearer nope"}});
  CHECK(remove.status == 403);

  Fixture disabled{ServiceOptions{}};
  auto off = disabled.call("POST", "/api/v1/admin/models", torus, {{"Authorization", "Bearer tok"}});
  CHECK(off.status == 403);
  CHECK(json::parse(off.body)["error"]["message"].get<std::string>().find("disabled") != std::string::npos);
  CHECK(disabled.call("GET", "/api/v1/healthz").body.find("\"models\":0") != std::string::npos);
}

TEST_CASE("ingest, list, get, similar, search and remove a small collection", "[api][service]") {
  Fixture f;
  auto a0 = f.ingest(mesh_off(ShapeKind::creature, 0, 4), "four-0", "four");
  auto a1 = f.ingest(mesh_off(ShapeKind::creature, 1, 4), "four-1", "four");
  auto t = f.ingest(mesh_off(ShapeKind::torus), "torus", "torus");
  CHECK(a0 < a1);
  CHECK(a1 < t);

  SECTION("identical bytes give the stored model back, 200 not 201") {
    auto again = f.admin("POST", "/api/v1/admin/models?name=other", mesh_off(ShapeKind::torus));
    REQUIRE(again.status == 200);
    auto body = json::parse(again.body);
    CHECK(body["id"] == t);
    CHECK(body["existed"] == true);
    CHECK(body["name"] == "torus");
  }

  SECTION("multipart ingest takes the name from the file name") {
    auto response = f.admin("POST", "/api/v1/admin/models",
                            multipart("mesh", "dir/sphere.off", mesh_off(ShapeKind::sphere)), {multipart_type});
    REQUIRE(response.status == 201);
    auto body = json::parse(response.body);
    CHECK(body["name"] == "sphere.off");
    CHECK(body["label"].is_null());
    CHECK(body["existed"] == false);
  }

  SECTION("list pages and filters by label") {
    auto all = json::parse(f.call("GET", "/api/v1/models").body);
    CHECK(all["total"] == 3);
    CHECK(all["models"].size() == 3);
    auto page = json::parse(f.call("GET", "/api/v1/models?offset=1&limit=1").body);
    REQUIRE(page["models"].size() == 1);
    CHECK(page["models"][0]["id"] == a1);
    auto fours = json::parse(f.call("GET", "/api/v1/models?label=four").body);
    CHECK(fours["total"] == 2);
    CHECK(f.call("GET", "/api/v1/models?limit=0").status == 400);
    CHECK(f.call("GET", "/api/v1/models?limit=1001").status == 400);
    CHECK(f.call("GET", "/api/v1/models?offset=-1").status == 400);
    // By cursor: each page's next_after is the next page's after, null at the end.
    auto first = json::parse(f.call("GET", "/api/v1/models?limit=2").body);
    REQUIRE(first["models"].size() == 2);
    CHECK(first["next_after"] == a1);
    auto rest = json::parse(f.call("GET", "/api/v1/models?limit=2&after=" + std::to_string(a1)).body);
    REQUIRE(rest["models"].size() == 1);
    CHECK(rest["models"][0]["id"] == t);
    CHECK(rest["next_after"].is_null());
    CHECK(rest["total"] == 3);
    CHECK(f.call("GET", "/api/v1/models?after=-3").status == 400);
  }

  SECTION("list filters by a part of the name; labels counts each label") {
    auto named = json::parse(f.call("GET", "/api/v1/models?name=FOUR").body);
    CHECK(named["total"] == 2);
    auto both = json::parse(f.call("GET", "/api/v1/models?name=our-1&label=four").body);
    REQUIRE(both["models"].size() == 1);
    CHECK(both["models"][0]["id"] == a1);
    CHECK(json::parse(f.call("GET", "/api/v1/models?name=").body)["total"] == 3);
    auto labels = json::parse(f.call("GET", "/api/v1/labels").body);
    CHECK(labels == json::parse(R"({"labels":[{"label":"four","models":2},{"label":"torus","models":1}]})"));
    CHECK(f.call("GET", "/api/v1/labels?x=1").status == 400);
  }

  SECTION("a stored model's display mesh: compact, bounded, cached by ETag") {
    const std::string path = "/api/v1/models/" + std::to_string(a0) + "/mesh";
    auto whole = f.call("GET", path);
    REQUIRE(whole.status == 200);
    CHECK(whole.content_type == "application/vnd.topomatch.mesh");
    CHECK(whole.body.substr(0, 4) == "TMM1");
    auto u32 = [](const std::string& b, std::size_t at) {
      std::uint32_t v = 0;
      for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b.at(at + i));
      return v;
    };
    auto model = json::parse(f.call("GET", "/api/v1/models/" + std::to_string(a0)).body);
    // The source mesh's counts: the file as read, not the refined surface the
    // descriptors are computed on.
    const auto refined_from = model["mesh"]["surface"]["refined_from"].get<std::uint32_t>();
    const auto as_read = refined_from > 0 ? refined_from : model["vertices"].get<std::uint32_t>();
    CHECK(u32(whole.body, 12) == as_read);
    CHECK(u32(whole.body, 4) == as_read);  // under the default limit: whole
    auto small = f.call("GET", path + "?max_vertices=300");
    REQUIRE(small.status == 200);
    CHECK(u32(small.body, 4) <= 330);
    CHECK(small.body.size() < whole.body.size() / 2);
    const auto etag = std::string(small.header("ETag").value_or(""));
    CHECK(etag.starts_with("\""));
    CHECK(etag != whole.header("ETag").value_or(""));  // the size asked for is part of it
    CHECK(small.header("Cache-Control") == "no-cache");
    auto again = f.call("GET", path + "?max_vertices=300", {}, {{"If-None-Match", etag}});
    CHECK(again.status == 304);
    CHECK(again.body.empty());
    // Asked again without the tag: the same bytes, from the cache this time.
    auto cached = f.call("GET", path + "?max_vertices=300");
    CHECK(cached.body == small.body);
    CHECK(cached.header("ETag") == etag);
    const std::string metrics = f.call("GET", "/api/v1/metrics").body;
    CHECK(metrics.find("topomatch_display_meshes_total{cache=\"hit\"} 1\n") != std::string::npos);
    CHECK(metrics.find("topomatch_display_meshes_total{cache=\"miss\"} 2\n") != std::string::npos);
    CHECK(f.call("GET", path + "?max_vertices=3").status == 400);
    CHECK(f.call("GET", path + "?max_vertices=many").status == 400);
    CHECK(f.call("GET", path + "?size=3").status == 400);
    CHECK(f.call("GET", "/api/v1/models/999/mesh").status == 404);
  }

  SECTION("an upload's display mesh, refused as a search refuses it") {
    auto shown = f.call("POST", "/api/v1/mesh?max_vertices=200", multipart("mesh", "t.off", mesh_off(ShapeKind::torus)),
                        {multipart_type});
    REQUIRE(shown.status == 200);
    CHECK(shown.content_type == "application/vnd.topomatch.mesh");
    CHECK(shown.header("Cache-Control") == "no-store");
    CHECK(shown.body.substr(0, 4) == "TMM1");
    auto bad = f.call("POST", "/api/v1/mesh", "OFF\n4 2 0\n0 0 0\n1 0\n");
    CHECK(bad.status == 422);
    CHECK(error_code(bad) == "parse_error");
    CHECK(f.call("POST", "/api/v1/mesh?k=2", mesh_off(ShapeKind::torus)).status == 400);
  }

  SECTION("get shows metadata, mesh report and points") {
    auto response = f.call("GET", "/api/v1/models/" + std::to_string(a0));
    REQUIRE(response.status == 200);
    auto body = json::parse(response.body);
    CHECK(body["name"] == "four-0");
    CHECK(body["label"] == "four");
    CHECK(body["metadata"]["source"] == "http");
    CHECK(body["mesh"]["vertices"].get<int>() > 500);
    CHECK(body["points"].size() == body["maxima"].get<std::size_t>() + body["saddles"].get<std::size_t>());
    CHECK(body["points"].size() > 0);
    CHECK(f.call("GET", "/api/v1/models/999").status == 404);
    CHECK(f.call("GET", "/api/v1/models/abc").status == 400);
    CHECK(f.call("GET", "/api/v1/models/0").status == 400);
  }

  SECTION("similar ranks the stored collection without the query itself") {
    auto response = f.call("GET", "/api/v1/models/" + std::to_string(a0) + "/similar?k=5");
    REQUIRE(response.status == 200);
    auto body = json::parse(response.body);
    CHECK(body["query"]["id"] == a0);
    auto results = body["results"];
    REQUIRE(results.size() == 2);
    for (const auto& r : results) {
      CHECK(r["id"] != a0);
      CHECK(r["score"].get<double>() >= 0.0);
      CHECK(r["score"].get<double>() <= 1.0);
      // The default method's terms, each a score; its points explain the match.
      for (const char* term : {"spectrum", "shapedna", "hks", "points"}) {
        CHECK(r["terms"][term].get<double>() > 0.0);
        CHECK(r["terms"][term].get<double>() <= 1.0);
      }
      CHECK_FALSE(r.contains("pairs"));
    }
    CHECK(body["method"] == "spectral");
    CHECK(results[0]["score"].get<double>() >= results[1]["score"].get<double>());
    auto paper = json::parse(f.call("GET", "/api/v1/models/" + std::to_string(a0) + "/similar?method=paper&k=5").body);
    CHECK(paper["method"] == "paper");
    for (const auto& r : paper["results"]) {
      CHECK(r.contains("saddle_score"));
      CHECK(r.contains("maximum_score"));
      CHECK(r["terms"].contains("saddles"));
    }
    CHECK(f.call("GET", "/api/v1/models/" + std::to_string(a0) + "/similar?method=topo&k=5").status == 200);
    auto dna = json::parse(f.call("GET", "/api/v1/models/" + std::to_string(a0) + "/similar?method=shapedna&k=5").body);
    CHECK(dna["results"].size() == 2);
    CHECK(f.call("GET", "/api/v1/models/" + std::to_string(a0) + "/similar?method=shapedna&explain=1").status == 400);
    CHECK(f.call("GET", "/api/v1/models/" + std::to_string(a0) + "/similar?method=heat").status == 400);
    CHECK(f.call("GET", "/api/v1/models/999/similar").status == 404);
    auto d2 = f.call("GET", "/api/v1/models/" + std::to_string(a0) + "/similar?method=d2&k=1");
    REQUIRE(d2.status == 200);
    CHECK(json::parse(d2.body)["results"].size() == 1);
  }

  SECTION("search by raw upload finds the identical model first, with explain pairs") {
    auto response = f.call("POST", "/api/v1/search?k=2&explain=1", mesh_off(ShapeKind::creature, 1, 4));
    REQUIRE(response.status == 200);
    auto body = json::parse(response.body);
    CHECK(body["query"]["mesh"]["vertices"].get<int>() > 500);
    CHECK(body["query"]["maxima"].get<int>() > 0);
    CHECK(body["query"].contains("extraction_ms"));
    CHECK(body.contains("took_ms"));
    REQUIRE(body["results"].size() == 2);
    CHECK(body["results"][0]["id"] == a1);
    CHECK(body["results"][0]["score"].get<double>() == Approx(1.0));
    CHECK(body["results"][0]["pairs"].size() > 0);
    CHECK(body["results"][0]["pairs"][0].contains("model_position"));
  }

  SECTION("spectral search expands the query by its nearest model unless expand=0; direct is the query's own score") {
    const std::string query = mesh_off(ShapeKind::creature, 1, 4);  // a1's mesh
    // As the query alone ranks (diffuse=0): the collection's graph re-orders
    // after the first.
    auto expanded = json::parse(f.call("POST", "/api/v1/search?k=3&diffuse=0", query).body);
    auto plain = json::parse(f.call("POST", "/api/v1/search?k=3&expand=0&diffuse=0", query).body);
    CHECK(expanded["expand"] == true);
    CHECK(plain["expand"] == false);
    REQUIRE(expanded["results"].size() == 3);
    REQUIRE(plain["results"].size() == 3);
    // The stored copy of the query is first either way, at 1.
    CHECK(expanded["results"][0]["id"] == a1);
    CHECK(expanded["results"][0]["score"].get<double>() == 1.0);
    CHECK(plain["results"][0]["id"] == a1);
    bool moved = false;
    for (std::size_t i = 0; i < 3; ++i) {
      const auto& p = plain["results"][i];
      CHECK(p["score"].get<double>() == p["direct"].get<double>());
      const auto& e = expanded["results"][i];
      moved = moved || e["score"].get<double>() != e["direct"].get<double>();
    }
    CHECK(moved);
    // The neighbour is the first result after the copy: D' = D(q, n) / 2, the
    // square root of its direct score.
    CHECK(expanded["results"][1]["score"].get<double>() ==
          Approx(std::sqrt(expanded["results"][1]["direct"].get<double>())).epsilon(1e-12));
    // The direct score is the same whichever way the list is ranked.
    for (const auto& e : expanded["results"])
      for (const auto& p : plain["results"])
        if (e["id"] == p["id"]) CHECK(e["direct"].get<double>() == p["direct"].get<double>());
    auto similar = f.call("GET", "/api/v1/models/" + std::to_string(a1) + "/similar?k=2&expand=0");
    REQUIRE(similar.status == 200);
    CHECK(json::parse(similar.body)["expand"] == false);
    CHECK(f.call("GET", "/api/v1/models/" + std::to_string(a1) + "/similar?expand=2").status == 400);
    // Turning expansion off for a method that has none asks for nothing: accepted, as explain=0 is.
    CHECK(f.call("POST", "/api/v1/search?k=1&method=paper&expand=0", query).status == 200);
    CHECK_FALSE(json::parse(f.call("POST", "/api/v1/search?k=1&method=paper", query).body).contains("expand"));
  }

  SECTION("spectral search ranks by the collection unless diffuse=0; each result says via which models") {
    const std::string query = mesh_off(ShapeKind::creature, 1, 4);  // a1's mesh
    auto diffused = json::parse(f.call("POST", "/api/v1/search?k=3", query).body);
    auto alone = json::parse(f.call("POST", "/api/v1/search?k=3&diffuse=0&expand=0", query).body);
    CHECK(diffused["diffused"] == true);
    CHECK(alone["diffused"] == false);
    REQUIRE(diffused["results"].size() == 3);
    CHECK(diffused["results"][0]["id"] == a1);  // the direct first stays first
    bool any_via = false;
    for (const auto& r : diffused["results"]) {
      REQUIRE(r["via"].is_array());
      for (const auto& v : r["via"]) {
        CHECK(v["id"] != r["id"]);
        CHECK(v["name"].is_string());
        any_via = true;
      }
    }
    CHECK(any_via);
    for (const auto& r : alone["results"]) {
      CHECK(r["via"].empty());
      CHECK(r["score"].get<double>() == r["direct"].get<double>());
    }
    auto similar = json::parse(f.call("GET", "/api/v1/models/" + std::to_string(a1) + "/similar?k=2").body);
    CHECK(similar["diffused"] == true);
    for (const auto& r : similar["results"])
      for (const auto& v : r["via"]) CHECK(v["id"] != a1);
    CHECK(f.call("GET", "/api/v1/models/" + std::to_string(a1) + "/similar?diffuse=yes").status == 200);
    auto bad = f.call("GET", "/api/v1/models/" + std::to_string(a1) + "/similar?diffuse=2");
    CHECK(bad.status == 400);
    CHECK(bad.body.find("diffuse") != std::string::npos);
    CHECK(f.call("POST", "/api/v1/search?k=1&method=d2&diffuse=1", query).status == 400);
    CHECK(f.call("POST", "/api/v1/search?k=1&method=d2&diffuse=0", query).status == 200);
  }

  SECTION("search by multipart upload, with wt/ws and the format named") {
    auto response = f.call("POST", "/api/v1/search?k=1&wt=0.2&ws=0.8&format=off",
                           multipart("mesh", "t.off", mesh_off(ShapeKind::torus)), {multipart_type});
    REQUIRE(response.status == 200);
    auto body = json::parse(response.body);
    REQUIRE(body["results"].size() == 1);
    CHECK(body["results"][0]["id"] == t);
    CHECK_FALSE(body["results"][0].contains("pairs"));
    // The query's own points come without explain: the page marks them on its preview.
    CHECK(body["query"]["points"].size() == body["query"]["maxima"].get<std::size_t>() + body["query"]["saddles"].get<std::size_t>());
  }

  SECTION("remove takes the model out of lists and rankings") {
    auto removed = f.admin("DELETE", "/api/v1/admin/models/" + std::to_string(a1));
    REQUIRE(removed.status == 200);
    CHECK(f.call("GET", "/api/v1/models/" + std::to_string(a1)).status == 404);
    CHECK(f.admin("DELETE", "/api/v1/admin/models/" + std::to_string(a1)).status == 404);
    auto results = json::parse(f.call("GET", "/api/v1/models/" + std::to_string(a0) + "/similar").body)["results"];
    REQUIRE(results.size() == 1);
    CHECK(results[0]["id"] == t);
    CHECK(json::parse(f.call("GET", "/api/v1/healthz").body)["models"] == 2);
    CHECK(f.call("GET", "/api/v1/metrics").body.find("topomatch_models_stored 2\n") != std::string::npos);
  }
}

TEST_CASE("concurrent ingest and delete leave the snapshot holding exactly the stored models",
          "[api][service][concurrency]") {
  // The deleter waits on the next id (ids are sequential and guessable), so
  // its DELETE lands right after the store commits the ingest: if put+insert
  // and remove+erase were not one step each, the insert would resurrect a
  // removed model in the snapshot. Odd ids are deleted, even ones kept.
  Fixture f;
  constexpr int ingests = 48;
  const std::string& base = mesh_off(ShapeKind::torus);
  std::atomic<bool> ingesting{true};
  std::vector<unsigned> ingest_status;
  std::vector<unsigned> delete_status;

  std::thread ingester([&] {
    for (int i = 0; i < ingests; ++i) {
      // Trailing blank lines: distinct bytes (no "existed" shortcut), same mesh.
      auto response = f.admin("POST", "/api/v1/admin/models?name=m" + std::to_string(i), base + std::string(i + 1, '\n'));
      ingest_status.push_back(response.status);
    }
    ingesting = false;
  });
  std::thread deleter([&] {
    std::int64_t next = 1;
    while (next <= ingests) {
      if (next % 2 == 0) {
        ++next;
        continue;
      }
      bool done = !ingesting.load();
      auto response = f.admin("DELETE", "/api/v1/admin/models/" + std::to_string(next));
      if (response.status == 200) {
        delete_status.push_back(response.status);
        ++next;
      } else if (response.status != 404 || done) {
        delete_status.push_back(response.status);  // 404 after all ingests: a failed ingest
        ++next;
      }
    }
  });
  ingester.join();
  deleter.join();

  CHECK(std::count(ingest_status.begin(), ingest_status.end(), 201u) == ingests);
  CHECK(std::count(delete_status.begin(), delete_status.end(), 200u) == ingests / 2);

  auto listed = json::parse(f.call("GET", "/api/v1/models?limit=1000").body);
  std::set<std::int64_t> stored;
  for (const auto& model : listed["models"]) stored.insert(model["id"].get<std::int64_t>());
  const auto data = f.index.snapshot();
  const auto ids = data->ids();
  std::set<std::int64_t> ranked(ids.begin(), ids.end());
  CHECK(ranked == stored);
  CHECK(stored.size() == ingests / 2);
  CHECK(std::all_of(stored.begin(), stored.end(), [](std::int64_t id) { return id % 2 == 0; }));
}

TEST_CASE("a database locked by another process answers 503 database_busy with Retry-After", "[api][service]") {
  topomatch::testing::TempDir dir;
  const auto path = dir / "models.db";
  index::IndexOptions options;
  options.store.busy_timeout = std::chrono::milliseconds(50);
  auto index = index::Index::open(path, options);
  REQUIRE(index);
  Service service(*index, Fixture::with_token());
  sqlite3* other = nullptr;
  REQUIRE(sqlite3_open(path.string().c_str(), &other) == SQLITE_OK);
  REQUIRE(sqlite3_exec(other, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr) == SQLITE_OK);
  Request ingest{"POST", "/api/v1/admin/models?name=t", {{"Authorization", "Bearer tok"}}, mesh_off(ShapeKind::torus)};
  const Response busy = service.handle_request(ingest);
  CHECK(busy.status == 503);
  CHECK(error_code(busy) == "database_busy");
  CHECK(std::any_of(busy.headers.begin(), busy.headers.end(), [](const Header& h) { return h.name == "Retry-After"; }));
  // Reads on their own connections are not held up by the lock.
  CHECK(service.handle_request(Request{"GET", "/api/v1/models", {}, {}}).status == 200);
  REQUIRE(sqlite3_exec(other, "ROLLBACK", nullptr, nullptr, nullptr) == SQLITE_OK);
  sqlite3_close(other);
  CHECK(service.handle_request(ingest).status == 201);
}

TEST_CASE("search parameters are validated and named", "[api][service]") {
  Fixture f;
  const std::string& torus = mesh_off(ShapeKind::torus);
  for (const char* query : {"k=0", "k=1001", "k=x", "wt=1.5", "ws=-0.1", "wt=abc", "method=zz", "explain=maybe",
                            "format=png", "kk=3", "method=d2&explain=1", "exact=perhaps", "candidates=5", "expand=perhaps", "method=d2&expand=1", "method=paper&expand=yes",
                            "candidates=10001", "candidates=x"}) {
    INFO(query);
    auto response = f.call("POST", std::string("/api/v1/search?") + query, torus);
    CHECK(response.status == 400);
    CHECK(error_code(response) == "bad_parameter");
  }
  // A collection below the prefilter's size is ranked exhaustively, exact or not.
  for (const char* query : {"exact=1", "exact=0&candidates=50", ""}) {
    auto response = f.call("POST", std::string("/api/v1/search?") + query, torus);
    REQUIRE(response.status == 200);
    CHECK(json::parse(response.body)["prefiltered"] == false);
  }
  auto k = f.call("POST", "/api/v1/search?k=0", torus);
  CHECK(json::parse(k.body)["error"]["message"].get<std::string>().find("'k'") != std::string::npos);
}

TEST_CASE("upload errors: unknown format 415, unreadable 422 with the reason, too large 413", "[api][service]") {
  ServiceOptions options;
  options.max_body_bytes = 1 << 20;
  options.analyze.read.max_vertices = 600;
  Fixture f{options};

  auto unknown = f.call("POST", "/api/v1/search", std::string("\x89PNG\r\n\x1a\n not a mesh at all", 26));
  CHECK(unknown.status == 415);
  CHECK(error_code(unknown) == "unknown_format");

  auto broken = f.call("POST", "/api/v1/describe", "OFF\n3 1 0\n0 0 0\n1 0 zzz\n", {{"Content-Type", "model/x-off"}});
  CHECK(broken.status == 422);
  CHECK_FALSE(json::parse(broken.body)["error"]["message"].get<std::string>().empty());

  auto empty = f.call("POST", "/api/v1/search", "");
  CHECK(empty.status == 422);
  CHECK(error_code(empty) == "empty_input");

  auto big_mesh = f.call("POST", "/api/v1/search", mesh_off(ShapeKind::torus));
  CHECK(big_mesh.status == 413);
  CHECK(error_code(big_mesh) == "mesh_too_large");

  auto big_body = f.call("POST", "/api/v1/search", std::string((1 << 20) + 1, ' '));
  CHECK(big_body.status == 413);
  CHECK(error_code(big_body) == "body_too_large");

  auto no_file = f.call("POST", "/api/v1/search",
                        "--BOUNDARY\r\nContent-Disposition: form-data; name=\"k\"\r\n\r\n3\r\n--BOUNDARY--\r\n",
                        {multipart_type});
  CHECK(no_file.status == 400);
  auto no_boundary = f.call("POST", "/api/v1/search", "x", {{"Content-Type", "multipart/form-data"}});
  CHECK(no_boundary.status == 400);
}

TEST_CASE("describe returns the descriptor of an upload and stores nothing", "[api][service]") {
  Fixture f;
  auto response = f.call("POST", "/api/v1/describe", multipart("file", "torus.off", mesh_off(ShapeKind::torus)),
                         {multipart_type});
  REQUIRE(response.status == 200);
  auto body = json::parse(response.body);
  CHECK(body["mesh"]["genus"] == 1);
  CHECK(body["descriptor"]["points"].size() > 0);
  CHECK(body["d2"].size() > 0);
  CHECK(json::parse(f.call("GET", "/api/v1/healthz").body)["models"] == 0);
}

TEST_CASE("classify tells the server which requests are heavy", "[api][service]") {
  CHECK(classify("POST", "/api/v1/search?k=3").heavy);
  CHECK(classify("POST", "/api/v1/search?k=3").endpoint == "search");
  CHECK(classify("GET", "/api/v1/models/3/similar").heavy);
  CHECK_FALSE(classify("GET", "/api/v1/healthz").heavy);
  CHECK(classify("GET", "/api/v1/nope").endpoint == "unmatched");
  // Outside /api/ is the page's files, counted together whether found or not.
  CHECK(classify("GET", "/nope").endpoint == "static");
  CHECK_FALSE(classify("GET", "/").heavy);
  CHECK(classify("GET", "/api/v1/models/3/mesh").heavy);
  CHECK(classify("POST", "/api/v1/mesh").heavy);
  CHECK_FALSE(classify("GET", "/api/v1/labels").heavy);
  CHECK(classify("GET", "bad target").endpoint == "unmatched");
}

TEST_CASE("a parameter given twice is refused, naming it", "[api][service]") {
  Fixture f;
  const auto id = f.ingest(mesh_off(ShapeKind::torus), "torus", "ring");
  for (const std::string& target : {"/api/v1/models/" + std::to_string(id) + "/similar?k=2&k=3",
                                    std::string("/api/v1/models?limit=1&offset=0&limit=2"),
                                    std::string("/api/v1/search?method=d2&method=paper")}) {
    INFO(target);
    const auto reply = f.call(target.find("search") != std::string::npos ? "POST" : "GET", target,
                              mesh_off(ShapeKind::torus));
    CHECK(reply.status == 400);
    CHECK(error_code(reply) == "bad_parameter");
    CHECK(json::parse(reply.body)["error"]["message"].get<std::string>().find("more than once") != std::string::npos);
  }
}

TEST_CASE("HEAD is routed as GET, Allow lists it", "[api][service]") {
  Fixture f;
  const auto id = f.ingest(mesh_off(ShapeKind::torus), "torus", "ring");
  const auto get = f.call("GET", "/api/v1/models/" + std::to_string(id));
  const auto head = f.call("HEAD", "/api/v1/models/" + std::to_string(id));
  CHECK(head.status == 200);
  CHECK(head.body == get.body);  // the server, not the handler, leaves the body out
  CHECK(f.call("HEAD", "/api/v1/healthz").status == 200);
  const auto not_for_post = f.call("HEAD", "/api/v1/search");
  CHECK(not_for_post.status == 405);
  CHECK(f.call("PUT", "/api/v1/models").header("Allow") == "GET, HEAD");
  CHECK(classify("HEAD", "/api/v1/models/1/similar").endpoint == "similar");
}

TEST_CASE("metadata never shows a server path", "[api][service]") {
  Fixture f;
  // As an older build recorded a command-line ingest: the absolute path.
  const std::string& torus = mesh_off(ShapeKind::torus);
  auto analysis = analyze(std::as_bytes(std::span(torus.data(), torus.size())), MeshFormat::off);
  REQUIRE(analysis);
  auto stored = f.index.put(storage::new_model("torus.off", torus, *analysis, std::nullopt,
                                               R"({"source":"/srv/secret/models/torus.off"})"));
  REQUIRE(stored);
  const auto reply = f.call("GET", "/api/v1/models/" + std::to_string(stored->record.id));
  REQUIRE(reply.status == 200);
  CHECK(reply.body.find("/srv/secret") == std::string::npos);
  const auto metadata = json::parse(reply.body)["metadata"];
  CHECK(metadata["source"] == "cli");
  CHECK(metadata["path"] == "torus.off");
}

TEST_CASE("search and describe uploads have their own vertex limit and CPU-time budget", "[api][service]") {
  ServiceOptions options = Fixture::with_token();
  options.max_query_vertices = 500;
  Fixture small(options);
  const std::string& big = mesh_off(ShapeKind::torus);  // 800 vertices
  for (const char* target : {"/api/v1/search", "/api/v1/describe", "/api/v1/mesh"}) {
    INFO(target);
    const auto refused = small.call("POST", target, big);
    CHECK(refused.status == 413);
    CHECK(error_code(refused) == "mesh_too_large");
    CHECK(json::parse(refused.body)["error"]["message"].get<std::string>().find("max_query_vertices 500") !=
          std::string::npos);
  }
  // Admin ingest keeps the general read limit.
  CHECK(small.admin("POST", "/api/v1/admin/models?name=t", big).status == 201);

  options = Fixture::with_token();
  options.query_cpu_budget = std::chrono::milliseconds(1);
  Fixture tight(options);
  const auto costly = tight.call("POST", "/api/v1/search", big);
  CHECK(costly.status == 422);
  CHECK(error_code(costly) == "budget_exceeded");
  CHECK(json::parse(costly.body)["error"]["message"].get<std::string>().find("1 ms") != std::string::npos);
  CHECK(tight.admin("POST", "/api/v1/admin/models?name=t", big).status == 201);

  // A query whose client has gone stops at its first check, on every
  // endpoint that reads an upload; an ingest is never cut short.
  Fixture plain;
  const auto gone = std::make_shared<std::atomic<bool>>(true);
  for (const char* target : {"/api/v1/search", "/api/v1/describe", "/api/v1/mesh"}) {
    INFO(target);
    Request request{"POST", target, {}, big};
    request.cancelled = gone;
    const auto stopped = plain.service.handle_request(request);
    CHECK(error_code(stopped) == "budget_exceeded");
    CHECK(json::parse(stopped.body)["error"]["message"].get<std::string>().find("the client closed the connection") !=
          std::string::npos);
  }
  Request ingest{"POST", "/api/v1/admin/models?name=kept", {{"Authorization", "Bearer tok"}}, big};
  ingest.cancelled = gone;
  CHECK(plain.service.handle_request(ingest).status == 201);
  // Not gone: answered.
  Request kept{"POST", "/api/v1/describe", {}, big};
  kept.cancelled = std::make_shared<std::atomic<bool>>(false);
  CHECK(plain.service.handle_request(kept).status == 200);
}

TEST_CASE("a query over query_simplify_vertices is simplified, answered, and says so", "[api][service]") {
  ServiceOptions options = Fixture::with_token();
  options.query_simplify_vertices = 300;
  Fixture f(options);
  const std::string& torus = mesh_off(ShapeKind::torus);  // about 800 vertices
  REQUIRE(f.admin("POST", "/api/v1/admin/models?name=torus", torus).status == 201);  // stored whole
  REQUIRE(f.admin("POST", "/api/v1/admin/models?name=sphere", mesh_off(ShapeKind::sphere)).status == 201);
  const auto described = f.call("POST", "/api/v1/describe", torus);
  REQUIRE(described.status == 200);
  const auto mesh = json::parse(described.body)["mesh"];
  INFO(mesh.dump());
  const int read = mesh["input_vertices"].get<int>();
  CHECK(read > 700);
  CHECK(mesh["vertices"].get<int>() <= 300);
  CHECK(mesh["vertices"].get<int>() >= 250);
  CHECK(mesh["warnings"].dump().find("simplified from " + std::to_string(read) + " to ") != std::string::npos);
  CHECK(mesh["warnings"].dump().find("--query-simplify-vertices") != std::string::npos);  // the flag, not an internal
  const auto found = f.call("POST", "/api/v1/search", torus);
  REQUIRE(found.status == 200);
  const auto body = json::parse(found.body);
  CHECK(body["query"]["mesh"]["vertices"].get<int>() <= 300);
  REQUIRE(body["results"].size() == 2);
  CHECK(body["results"][0]["name"] == "torus");  // its own simplified copy finds it first
  CHECK(body["results"][0]["score"].get<double>() > body["results"][1]["score"].get<double>());
}

TEST_CASE("a 6-vertex query is refined and ranked, unrefined it is a 422 naming the query", "[api][service]") {
  const std::string tiny(topomatch::testing::octahedron_off);  // 6 vertices: 5 eigenvalues, not 60
  {
    Fixture f(Fixture::with_token());
    REQUIRE(f.admin("POST", "/api/v1/admin/models?name=torus", mesh_off(ShapeKind::torus)).status == 201);
    const auto found = f.call("POST", "/api/v1/search", tiny);
    REQUIRE(found.status == 200);
    const auto surface = json::parse(found.body)["query"]["mesh"]["surface"];
    CHECK(surface["refined_from"] == 6);
    CHECK(surface["described"] == "refined");
    CHECK(f.admin("POST", "/api/v1/admin/models?name=tiny", tiny).status == 201);
    CHECK(f.call("POST", "/api/v1/search", mesh_off(ShapeKind::torus)).status == 200);
  }
  ServiceOptions unrefined = Fixture::with_token();
  unrefined.analyze.refine_below = 0;
  Fixture f(unrefined);
  REQUIRE(f.admin("POST", "/api/v1/admin/models?name=torus", mesh_off(ShapeKind::torus)).status == 201);
  const auto refused = f.call("POST", "/api/v1/search", tiny);
  CHECK(refused.status == 422);
  CHECK(error_code(refused) == "descriptor_failed");
  const std::string message = json::parse(refused.body)["error"]["message"].get<std::string>();
  CHECK(message.find("too small for the spectral method") != std::string::npos);
  CHECK(message.find("reindex") == std::string::npos);
  // Nor can it be stored to break every later spectral search.
  CHECK(f.admin("POST", "/api/v1/admin/models?name=tiny", tiny).status == 422);
  CHECK(f.call("POST", "/api/v1/search", mesh_off(ShapeKind::torus)).status == 200);
  // The paper method describes it.
  CHECK(f.call("POST", "/api/v1/search?method=paper", tiny).status == 200);
}

TEST_CASE("the page's files are answered outside /api/, the API's errors inside it", "[api][service]") {
  static const std::array<StaticAsset, 2> assets{{
      {"/", "text/html; charset=utf-8", "<!doctype html>", "", "\"p1\""},
      {"/js/app.js", "text/javascript; charset=utf-8", "export {};", "", "\"a1\""},
  }};
  ServiceOptions options;
  options.assets = assets;
  Fixture f(options);
  auto page = f.call("GET", "/");
  CHECK(page.status == 200);
  CHECK(page.content_type == "text/html; charset=utf-8");
  CHECK(page.body == "<!doctype html>");
  CHECK(page.header("Content-Security-Policy"));
  CHECK(f.call("GET", "/js/app.js?v=2").body == "export {};");  // a query string does not matter
  auto post = f.call("POST", "/js/app.js", "x");
  CHECK(post.status == 405);
  CHECK(post.header("Allow") == "GET, HEAD");
  // HEAD is answered as GET here; the server leaves the body out.
  CHECK(f.call("HEAD", "/js/app.js").body == "export {};");
  CHECK(f.call("HEAD", "/api/v1/healthz").status == 200);  // as every GET route
  auto missing = f.call("GET", "/js/none.js");
  CHECK(missing.status == 404);
  CHECK(error_code(missing) == "not_found");
  CHECK(f.call("GET", "/api/v1/healthz").status == 200);

  Fixture without;  // no assets: no page
  CHECK(without.call("GET", "/").status == 404);
}

TEST_CASE("every answer, JSON and errors alike, says X-Content-Type-Options: nosniff", "[api][service]") {
  Fixture f(Fixture::with_token());
  for (const char* path : {"/api/v1/healthz", "/api/v1/models", "/api/v1/models/404", "/api/v1/nothing-here"}) {
    const auto r = f.call("GET", path);
    INFO(path << " " << r.status);
    CHECK(r.header("X-Content-Type-Options") == "nosniff");
  }
  CHECK(f.call("POST", "/api/v1/search", "not a mesh").header("X-Content-Type-Options") == "nosniff");
}

TEST_CASE("a long method or path is not echoed whole, booleans say every spelling they take", "[api][service]") {
  Fixture f(Fixture::with_token());
  const std::string method(10000, 'X');
  const auto refused = f.call(method, "/api/v1/healthz");
  CHECK(refused.status == 405);
  const std::string message = json::parse(refused.body)["error"]["message"].get<std::string>();
  CHECK(message.size() < 200);
  CHECK(message.find("(10000 bytes)") != std::string::npos);
  // TRUE is a spelling of true; a wrong value is told which ones there are.
  REQUIRE(f.admin("POST", "/api/v1/admin/models?name=torus", mesh_off(ShapeKind::torus)).status == 201);
  CHECK(f.call("GET", "/api/v1/models/1/similar?explain=TRUE").status == 200);
  const auto bad = f.call("GET", "/api/v1/models/1/similar?explain=maybe");
  CHECK(bad.status == 400);
  CHECK(json::parse(bad.body)["error"]["message"].get<std::string>().find("true, yes or on") != std::string::npos);
}

TEST_CASE("a name or label that is not UTF-8 is refused before anything is stored", "[api][service]") {
  Fixture f(Fixture::with_token());
  const auto name = f.admin("POST", "/api/v1/admin/models?name=caf%C3", mesh_off(ShapeKind::torus));
  CHECK(name.status == 400);
  CHECK(error_code(name) == "bad_parameter");
  const auto label = f.admin("POST", "/api/v1/admin/models?name=t&label=%FF", mesh_off(ShapeKind::torus));
  CHECK(label.status == 400);
  CHECK(json::parse(f.call("GET", "/api/v1/healthz").body)["models"] == 0);
  CHECK(f.admin("POST", "/api/v1/admin/models?name=caf%C3%A9", mesh_off(ShapeKind::torus)).status == 201);
}
