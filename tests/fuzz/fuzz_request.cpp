// libFuzzer target for a whole request through api::Service::handle_request,
// the code between Beast and core: route matching, the query string, headers,
// raw and multipart bodies, the format hint, auth, the page's files (ETag and
// Accept-Encoding matching), and the JSON answers built
// from client bytes (names, labels, filenames may be any bytes). The input is
// "METHOD\nTARGET\n" then "Name: value\n" header lines, an empty line and the
// body. The head is first rendered as the server receives it (CRLF lines; a
// header line that starts with a space is a folded continuation) and checked
// by api::framing_error, as the server does before Beast parses it: a refused
// head must be a 400, and is not handled further. Reads go to one service over an in-memory store holding one model;
// admin writes go to a fresh empty service each time, so that no input
// changes what later inputs see. Checks: the status is the one the error
// table gives the code, every JSON answer parses, the answers that are not
// JSON are the few kinds that may be, and no answer is
// internal_error (an exception that reached the catch-all, or a broken invariant).
#include "topomatch/api/http_error.hpp"
#include "topomatch/api/request_head.hpp"
#include "topomatch/api/service.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <string_view>

namespace {
using namespace topomatch;

void check(bool ok) {
  if (!ok) std::abort();
}

constexpr std::string_view admin_token = "t";

const std::array<api::StaticAsset, 2> page_assets{{
    {"/", "text/html; charset=utf-8", "<!doctype html>", "", "\"p1\""},
    {"/app.js", "text/javascript; charset=utf-8", "export {};", "GZ", "\"a1\""},
}};

api::ServiceOptions service_options() {
  api::ServiceOptions options;
  options.admin_token = std::string(admin_token);
  // Small limits keep each input fast; the limit checks themselves are fuzzed.
  options.max_body_bytes = 1 << 20;
  options.analyze.read.max_vertices = 3000;
  options.analyze.read.max_faces = 6000;
  options.max_k = 50;
  options.assets = page_assets;
  return options;
}

struct Instance {
  index::Index index;
  api::Service service;
  explicit Instance(index::Index opened) : index(std::move(opened)), service(index, service_options()) {}
};

std::unique_ptr<Instance> empty_instance() {
  auto index = index::Index::open(":memory:");
  check(index.has_value());
  return std::make_unique<Instance>(std::move(*index));
}

/// A closed ellipsoid (2 x 1 x 0.7) as OFF: poles plus `stacks - 1` rings of
/// `slices` vertices. Written here rather than generated, so that the seed
/// model does not change with the shape generator.
std::string ellipsoid_off(int stacks, int slices) {
  const double pi = std::acos(-1.0);
  std::string vertices, faces;
  int vertex_count = 0, face_count = 0;
  const auto vertex = [&](double x, double y, double z) {
    vertices += std::to_string(2.0 * x) + " " + std::to_string(y) + " " + std::to_string(0.7 * z) + "\n";
    return vertex_count++;
  };
  const auto face = [&](int a, int b, int c) {
    faces += "3 " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) + "\n";
    ++face_count;
  };
  const int north = vertex(0, 0, 1);
  for (int i = 1; i < stacks; ++i) {
    const double theta = pi * i / stacks;
    for (int j = 0; j < slices; ++j) {
      const double phi = 2 * pi * j / slices;
      vertex(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
    }
  }
  const int south = vertex(0, 0, -1);
  const auto ring = [&](int i, int j) { return 1 + (i - 1) * slices + (j % slices); };
  for (int j = 0; j < slices; ++j) {
    face(north, ring(1, j), ring(1, j + 1));
    face(south, ring(stacks - 1, j + 1), ring(stacks - 1, j));
    for (int i = 1; i + 1 < stacks; ++i) {
      face(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1));
      face(ring(i, j), ring(i + 1, j + 1), ring(i, j + 1));
    }
  }
  return "OFF\n" + std::to_string(vertex_count) + " " + std::to_string(face_count) + " 0\n" + vertices + faces;
}

/// The read-only instance: one stored model, so that search, similar and
/// explain rank against something.
Instance& shared_instance() {
  static std::unique_ptr<Instance> instance = [] {
    auto made = empty_instance();
    api::Request ingest{"POST", "/api/v1/admin/models?name=seed&label=ellipsoid", {{"Authorization", "Bearer t"}},
                        ellipsoid_off(16, 24)};
    const auto stored = made->service.handle_request(ingest);
    if (stored.status != 201) {
      std::fprintf(stderr, "fuzz_request: the seed model was not stored: %s\n", stored.body.c_str());
      std::abort();
    }
    return made;
  }();
  return *instance;
}

std::string_view next_line(std::string_view& rest) {
  const auto end = rest.find('\n');
  const std::string_view line = rest.substr(0, end);
  rest = end == std::string_view::npos ? std::string_view{} : rest.substr(end + 1);
  return line;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  api::Request request;
  request.method = std::string(next_line(rest));
  request.target = std::string(next_line(rest));
  std::string head = request.method + " " + request.target + " HTTP/1.1\r\nHost: fuzz\r\n";
  for (int fields = 0; !rest.empty() && fields < 32; ++fields) {
    const std::string_view line = next_line(rest);
    if (line.empty()) break;
    head += std::string(line) + "\r\n";
    const auto colon = line.find(':');
    const std::string_view name = line.substr(0, colon);
    std::string_view value = colon == std::string_view::npos ? std::string_view{} : line.substr(colon + 1);
    if (value.starts_with(' ')) value.remove_prefix(1);
    request.headers.push_back({std::string(name), std::string(value)});
  }
  request.body = std::string(rest);
  if (const auto refused = api::framing_error(head)) {
    check(refused->code == ErrorCode::bad_parameter && !refused->message.empty());
    check(api::error_response(*refused).status == 400);
    return 0;
  }

  const auto kind = api::classify(request.method, request.target);
  const bool writes = kind.endpoint == "admin_ingest" || kind.endpoint == "admin_remove";
  std::unique_ptr<Instance> fresh = writes ? empty_instance() : nullptr;
  Instance& instance = writes ? *fresh : shared_instance();
  const api::Response response = instance.service.handle_request(request);

  if (response.content_type != "application/json") {
    // Not JSON: the metrics, a display mesh, a file of the page, or a 304
    // (no body) when If-None-Match names the current ETag.
    const std::string_view e = kind.endpoint;
    const bool mesh = e == "mesh" || e == "model_mesh";
    check((response.status == 200 && (e == "metrics" || e == "static")) ||
          (response.status == 200 && mesh && response.body.starts_with("TMM1")) ||
          (response.status == 304 && response.body.empty() && (e == "static" || e == "model_mesh")));
    return 0;
  }
  const auto body = nlohmann::json::parse(response.body, nullptr, false);
  check(!body.is_discarded());
  if (response.status >= 400) {
    check(body.is_object() && body.contains("error") && body["error"].is_object());
    check(body["error"].contains("code") && body["error"]["code"].is_string());
    check(body["error"].contains("message") && body["error"]["message"].is_string());
    const std::string code = body["error"]["code"];
    const std::string message = body["error"]["message"];
    check(!message.empty());
    // internal_error is a bug by definition (an exception reached the catch-all,
    // or an invariant broke); a message may quote client bytes, so the code is checked.
    check(code != "internal_error");
    bool known = false;
    for (int c = 0; c <= static_cast<int>(ErrorCode::internal_error); ++c) {
      if (to_string(static_cast<ErrorCode>(c)) == code) {
        known = true;
        check(api::http_status(static_cast<ErrorCode>(c)) == response.status);
      }
    }
    check(known);
  } else {
    check(response.status == 200 || response.status == 201);
  }
  return 0;
}
