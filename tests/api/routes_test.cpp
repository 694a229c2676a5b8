#include "topomatch/api/routes.hpp"

#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <set>
#include <sstream>

using namespace topomatch;
using namespace topomatch::api;

TEST_CASE("match_route finds each route and its id segment", "[api][routes]") {
  auto search = match_route("POST", "/api/v1/search");
  REQUIRE(search);
  CHECK(search->route->id == RouteId::search);
  CHECK_FALSE(search->id);
  auto similar = match_route("GET", "/api/v1/models/42/similar");
  REQUIRE(similar);
  CHECK(similar->route->id == RouteId::similar);
  CHECK(similar->id == "42");
  auto get = match_route("GET", "/api/v1/models/abc");
  REQUIRE(get);
  CHECK(get->route->id == RouteId::get_model);
  CHECK(get->id == "abc");
  CHECK(match_route("DELETE", "/api/v1/admin/models/7")->route->id == RouteId::admin_remove);
  auto mesh = match_route("GET", "/api/v1/models/7/mesh");
  REQUIRE(mesh);
  CHECK(mesh->route->id == RouteId::model_mesh);
  CHECK(mesh->id == "7");
  CHECK(match_route("POST", "/api/v1/mesh")->route->id == RouteId::mesh);
  CHECK(match_route("GET", "/api/v1/labels")->route->id == RouteId::labels);
}

TEST_CASE("match_route: 404 for unknown paths, 405 with the allowed methods", "[api][routes]") {
  for (const char* path : {"/", "/api/v1", "/api/v1/search/", "/api/v1/models//similar", "/api/v2/search",
                           "/api/v1/models/1/similar/x"}) {
    INFO(path);
    auto m = match_route("GET", path);
    REQUIRE_FALSE(m);
    CHECK(m.error().code == ErrorCode::not_found);
  }
  auto wrong = match_route("GET", "/api/v1/search");
  REQUIRE_FALSE(wrong);
  CHECK(wrong.error().code == ErrorCode::method_not_allowed);
  CHECK(allowed_methods("/api/v1/search") == "POST");
  CHECK(allowed_methods("/api/v1/models") == "GET, HEAD");
  CHECK(allowed_methods("/nothing").empty());
}

TEST_CASE("every route has a unique method and pattern", "[api][routes]") {
  std::set<std::pair<std::string, std::string>> seen;
  std::set<std::string> names;
  for (const auto& route : routes()) {
    CHECK(seen.emplace(std::string(route.method), std::string(route.pattern)).second);
    CHECK(names.insert(std::string(route.name)).second);
  }
  CHECK(seen.size() == 12);
}

TEST_CASE("docs/openapi.yaml documents exactly the routes the server has", "[api][routes]") {
  // A line-based reader of the 'paths:' section: "  /path:" then "    method:".
  std::istringstream yaml(topomatch::testing::read_file(topomatch::testing::source_dir() / "docs/openapi.yaml"));
  std::set<std::pair<std::string, std::string>> documented;
  std::string line, path;
  bool in_paths = false;
  while (std::getline(yaml, line)) {
    if (line == "paths:") {
      in_paths = true;
      continue;
    }
    if (!in_paths) continue;
    if (!line.empty() && line[0] != ' ' && line[0] != '#') break;  // next top-level key
    if (line.starts_with("  /") && line.ends_with(":")) {
      path = line.substr(2, line.size() - 3);
    } else if (line.starts_with("    ") && line.size() > 5 && line[4] != ' ' && line.ends_with(":")) {
      std::string method = line.substr(4, line.size() - 5);
      if (method == "parameters") continue;
      std::transform(method.begin(), method.end(), method.begin(), [](unsigned char c) { return std::toupper(c); });
      documented.emplace(method, path);
    }
  }
  std::set<std::pair<std::string, std::string>> served;
  for (const auto& route : routes()) served.emplace(std::string(route.method), std::string(route.pattern));
  CHECK(documented == served);
}
