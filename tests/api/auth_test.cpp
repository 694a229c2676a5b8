#include "topomatch/api/auth.hpp"

#include <catch2/catch.hpp>

using namespace topomatch;
using namespace topomatch::api;

TEST_CASE("constant_time_equal compares content and length", "[api][auth]") {
  CHECK(constant_time_equal("secret", "secret"));
  CHECK(constant_time_equal("", ""));
  CHECK_FALSE(constant_time_equal("secret", "secreT"));
  CHECK_FALSE(constant_time_equal("secret", "secret2"));
  CHECK_FALSE(constant_time_equal("secret", ""));
  CHECK_FALSE(constant_time_equal(std::string_view("a\0b", 3), std::string_view("a\0c", 3)));
}

TEST_CASE("admin_authorized: 401 without a bearer token, 403 when wrong or disabled", "[api][auth]") {
  const std::optional<std::string_view> token = "s3cr3t";
  CHECK(admin_authorized("Bearer s3cr3t", token));
  CHECK(admin_authorized("bearer   s3cr3t  ", token));

  auto code = [](auto result) { return result ? std::string("ok") : std::string(to_string(result.error().code)); };
  CHECK(code(admin_authorized(std::nullopt, token)) == "unauthorized");
  CHECK(code(admin_authorized("Basic czNjcjN0", token)) == "unauthorized");
  CHECK(code(admin_authorized("Bearer", token)) == "unauthorized");
  CHECK(code(admin_authorized("Bearer ", token)) == "unauthorized");
  CHECK(code(admin_authorized("Bearers3cr3t", token)) == "unauthorized");
  CHECK(code(admin_authorized("Bearer s3cr3", token)) == "forbidden");
  CHECK(code(admin_authorized("Bearer s3cr3t!", token)) == "forbidden");
  CHECK(code(admin_authorized("Bearer s3cr3t", std::nullopt)) == "forbidden");
  CHECK(code(admin_authorized(std::nullopt, std::nullopt)) == "forbidden");
  CHECK(code(admin_authorized("Bearer x", std::string_view{})) == "forbidden");
}
