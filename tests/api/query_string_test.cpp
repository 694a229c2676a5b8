#include "topomatch/api/query_string.hpp"

#include <catch2/catch.hpp>

using namespace topomatch;
using namespace topomatch::api;

TEST_CASE("parse_target splits and decodes path and query", "[api][query_string]") {
  auto t = parse_target("/api/v1/search?k=5&wt=0.25&name=my%20cat+x&flag");
  REQUIRE(t);
  CHECK(t->path == "/api/v1/search");
  REQUIRE(t->query.size() == 4);
  CHECK(t->param("k") == "5");
  CHECK(t->param("name") == "my cat x");
  CHECK(t->param("flag") == "");
  CHECK_FALSE(t->param("missing"));
}

TEST_CASE("parse_target keeps the last of repeated parameters and drops fragments", "[api][query_string]") {
  auto t = parse_target("/a?k=1&k=2&&#frag");
  REQUIRE(t);
  CHECK(t->param("k") == "2");
  CHECK(t->query.size() == 2);
  auto plain = parse_target("/models/1");
  REQUIRE(plain);
  CHECK(plain->path == "/models/1");
  CHECK(plain->query.empty());
}

TEST_CASE("parse_target routes the path as sent: an escape in it, an encoded slash above all, is refused",
          "[api][query_string]") {
  for (const char* bad : {"/models/%31", "/api%2Fv1%2Fhealthz", "/api/v1/admin%2fmodels/3", "/api/v1/%61dmin/models/3",
                          "/api/v1/models%5C3"}) {
    auto t = parse_target(bad);
    INFO(bad);
    REQUIRE_FALSE(t);
    CHECK(t.error().code == ErrorCode::bad_parameter);
    CHECK(t.error().message.find("%-escape") != std::string::npos);
  }
  // The query is still decoded.
  auto t = parse_target("/api/v1/models?name=a%2Fb");
  REQUIRE(t);
  CHECK(t->param("name") == "a/b");
}

TEST_CASE("parse_target refuses malformed targets", "[api][query_string]") {
  for (const char* bad : {"", "api/v1", "/a%2", "/a%zz", "/a?x=%", "/a?x=%4", "/a%00b", "/a?x=%00"}) {
    auto t = parse_target(bad);
    INFO(bad);
    REQUIRE_FALSE(t);
    CHECK(t.error().code == ErrorCode::bad_parameter);
  }
}

TEST_CASE("parse_target bounds the parameter count", "[api][query_string]") {
  std::string target = "/a?";
  for (int i = 0; i < 65; ++i) target += "p" + std::to_string(i) + "=1&";
  auto t = parse_target(target);
  REQUIRE_FALSE(t);
  CHECK(t.error().message.find("too many") != std::string::npos);
  CHECK(parse_target(target, TargetLimits{100}));
}

TEST_CASE("int_param, double_param and bool_param name the bad parameter", "[api][query_string]") {
  auto t = *parse_target("/a?k=12&big=1001&neg=-1&junk=3x&wt=0.5&inf=inf&nan=nan&e=1&no=off&maybe=2");
  CHECK(*int_param(t, "k", 10, 1, 1000) == 12);
  CHECK(*int_param(t, "absent", 10, 1, 1000) == 10);
  for (const char* name : {"big", "neg", "junk", "wt"}) {
    auto v = int_param(t, name, 10, 1, 1000);
    INFO(name);
    REQUIRE_FALSE(v);
    CHECK(v.error().code == ErrorCode::bad_parameter);
    CHECK(v.error().message.find(std::string("'") + name + "'") != std::string::npos);
  }
  CHECK(*double_param(t, "wt", 0.1, 0.0, 1.0) == 0.5);
  CHECK_FALSE(double_param(t, "inf", 0.1, 0.0, 1.0));
  CHECK_FALSE(double_param(t, "nan", 0.1, 0.0, 1.0));
  CHECK_FALSE(double_param(t, "big", 0.1, 0.0, 1.0));
  CHECK(*bool_param(t, "e", false));
  CHECK_FALSE(*bool_param(t, "no", true));
  CHECK(*bool_param(t, "absent", true));
  CHECK_FALSE(bool_param(t, "maybe", false));
}

TEST_CASE("percent_decoded treats '+' as space only when asked", "[api][query_string]") {
  CHECK(*percent_decoded("a+b%2Bc", true) == "a b+c");
  CHECK(*percent_decoded("a+b", false) == "a+b");
  CHECK_FALSE(percent_decoded("%G0", true));
}
