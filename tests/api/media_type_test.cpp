#include "topomatch/api/media_type.hpp"

#include <catch2/catch.hpp>

using namespace topomatch;
using namespace topomatch::api;

TEST_CASE("parsed_media_type lower-cases type and keys and unquotes values", "[api][media_type]") {
  auto m = parsed_media_type(" Form-Data ; Name=\"a \\\"b\\\";c\" ; filename=x.off");
  REQUIRE(m);
  CHECK(m->type == "form-data");
  CHECK(m->param("name") == "a \"b\";c");
  CHECK(m->param("filename") == "x.off");
  CHECK_FALSE(m->param("Name"));
}

TEST_CASE("parsed_media_type refuses what it cannot read", "[api][media_type]") {
  CHECK_FALSE(parsed_media_type(""));
  CHECK_FALSE(parsed_media_type("; a=b"));
  CHECK_FALSE(parsed_media_type("text/plain; novalue"));
  CHECK_FALSE(parsed_media_type("text/plain; a=\"open"));
  CHECK_FALSE(parsed_media_type("text/plain; a=\"x\" junk"));
  std::string many = "text/plain";
  for (int i = 0; i < 17; ++i) many += "; p" + std::to_string(i) + "=1";
  CHECK_FALSE(parsed_media_type(many));
}

TEST_CASE("mesh_format_from_content_type maps mesh types and leaves generic ones to sniffing", "[api][media_type]") {
  CHECK(mesh_format_from_content_type("model/stl") == MeshFormat::stl);
  CHECK(mesh_format_from_content_type("model/x-off") == MeshFormat::off);
  CHECK(mesh_format_from_content_type("model/obj; charset=utf-8") == MeshFormat::obj);
  CHECK(mesh_format_from_content_type("application/x-ply") == MeshFormat::ply);
  CHECK(mesh_format_from_content_type("application/vnd.ms-pki.stl") == MeshFormat::stl);
  CHECK(mesh_format_from_content_type("application/octet-stream") == std::nullopt);
  CHECK(mesh_format_from_content_type("text/plain") == std::nullopt);
  CHECK(mesh_format_from_content_type("") == std::nullopt);
}
