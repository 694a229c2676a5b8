#include "topomatch/api/multipart.hpp"

#include <catch2/catch.hpp>

#include <random>

using namespace topomatch;
using namespace topomatch::api;

namespace {
std::string form(const std::string& boundary, const std::string& content) {
  return "--" + boundary + "\r\n" +
         "Content-Disposition: form-data; name=\"k\"\r\n\r\n5\r\n" +
         "--" + boundary + "\r\n" +
         "Content-Disposition: form-data; name=\"mesh\"; filename=\"cat.off\"\r\n" +
         "Content-Type: application/octet-stream\r\n\r\n" + content + "\r\n" +
         "--" + boundary + "--\r\n";
}
}  // namespace

TEST_CASE("multipart_boundary reads quoted and plain boundaries", "[api][multipart]") {
  CHECK(multipart_boundary("multipart/form-data; boundary=abc123") == "abc123");
  CHECK(multipart_boundary("Multipart/Form-Data; charset=utf-8; boundary=\"a b:c\"") == "a b:c");
  CHECK_FALSE(multipart_boundary("multipart/mixed; boundary=abc"));
  CHECK_FALSE(multipart_boundary("multipart/form-data"));
  CHECK_FALSE(multipart_boundary("multipart/form-data; boundary="));
  CHECK_FALSE(multipart_boundary("multipart/form-data; boundary=" + std::string(71, 'x')));
  CHECK_FALSE(multipart_boundary("multipart/form-data; boundary=\"unterminated"));
}

TEST_CASE("multipart_parts returns every part with its binary body intact", "[api][multipart]") {
  // The content holds CRLFs, dashes and a near-boundary so that only the exact
  // delimiter ends the part.
  std::string content = "OFF\r\n--XyZ\r\n\0binary\r\n--XyZ-not\xff";
  content.push_back('\0');
  std::string body = form("XyZZ", content);
  auto parts = multipart_parts(body, "XyZZ");
  REQUIRE(parts);
  REQUIRE(parts->size() == 2);
  CHECK((*parts)[0].name == "k");
  CHECK((*parts)[0].body == "5");
  CHECK((*parts)[0].filename.empty());
  CHECK((*parts)[1].name == "mesh");
  CHECK((*parts)[1].filename == "cat.off");
  CHECK((*parts)[1].content_type == "application/octet-stream");
  CHECK((*parts)[1].body == content);
}

TEST_CASE("multipart_parts skips a preamble and accepts an empty part", "[api][multipart]") {
  std::string body = "preamble text\r\n--b\r\nContent-Disposition: form-data; name=\"f\"; filename=\"\"\r\n\r\n\r\n--b--";
  auto parts = multipart_parts(body, "b");
  REQUIRE(parts);
  REQUIRE(parts->size() == 1);
  CHECK((*parts)[0].body.empty());
}

TEST_CASE("multipart_parts refuses malformed bodies", "[api][multipart]") {
  const std::string good = form("bnd", "data");
  std::vector<std::string> bad = {
      "",
      "no boundary at all",
      "--bnd",                                                      // nothing after the delimiter
      "--bnd\r\n",                                                  // headers not terminated
      "--bnd\r\nContent-Disposition: form-data; name=\"a\"\r\n\r\nbody without end",
      "--bnd\r\nContent-Type: text/plain\r\n\r\nx\r\n--bnd--",     // no Content-Disposition
      "--bnd\r\nContent-Disposition: attachment; name=\"a\"\r\n\r\nx\r\n--bnd--",
      "--bnd\r\nContent-Disposition: form-data\r\n\r\nx\r\n--bnd--",  // no name
      "--bnd\r\nbroken header\r\n\r\nx\r\n--bnd--",
      "--bndX\r\n",
      good.substr(0, good.size() - 12),                            // truncated before the close
  };
  for (const auto& body : bad) {
    INFO(body);
    auto parts = multipart_parts(body, "bnd");
    REQUIRE_FALSE(parts);
    CHECK(parts.error().code == ErrorCode::bad_parameter);
  }
}

TEST_CASE("multipart_parts enforces its limits", "[api][multipart]") {
  std::string many;
  for (int i = 0; i < 17; ++i) many += "--b\r\nContent-Disposition: form-data; name=\"p\"\r\n\r\nx\r\n";
  many += "--b--";
  CHECK_FALSE(multipart_parts(many, "b"));
  CHECK(multipart_parts(many, "b", MultipartLimits{32, 8, 1024}));

  std::string headers = "--b\r\nContent-Disposition: form-data; name=\"p\"\r\n";
  for (int i = 0; i < 8; ++i) headers += "X-H: 1\r\n";
  headers += "\r\nx\r\n--b--";
  CHECK_FALSE(multipart_parts(headers, "b"));

  std::string long_line = "--b\r\nContent-Disposition: form-data; name=\"" + std::string(2000, 'n') + "\"\r\n\r\nx\r\n--b--";
  CHECK_FALSE(multipart_parts(long_line, "b"));
}

TEST_CASE("multipart_parts survives random and mutated input", "[api][multipart]") {
  // Not a fuzzer, but thousands of hostile bodies must parse or fail cleanly
  // (run under ASan by `make asan`), and any part must lie inside the body.
  std::mt19937 rng(7);
  const std::string seed = form("q", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  std::size_t parsed = 0;
  for (int round = 0; round < 5000; ++round) {
    std::string body = seed;
    int edits = 1 + static_cast<int>(rng() % 8);
    for (int e = 0; e < edits; ++e) {
      std::size_t at = rng() % body.size();
      switch (rng() % 3) {
        case 0: body[at] = static_cast<char>(rng()); break;
        case 1: body.erase(at, 1 + rng() % 8); break;
        default: body.insert(at, std::string(1 + rng() % 4, "\r\n-q\""[rng() % 5])); break;
      }
      if (body.empty()) body = "x";
    }
    auto parts = multipart_parts(body, "q");
    if (!parts) continue;
    ++parsed;
    for (const auto& part : *parts) {
      REQUIRE(part.body.data() >= body.data());
      REQUIRE(part.body.data() + part.body.size() <= body.data() + body.size());
    }
  }
  CHECK(parsed > 0);
}
