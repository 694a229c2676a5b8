// libFuzzer target for the multipart/form-data parser (api/multipart.hpp),
// which reads upload bodies straight from the network. The input is a
// Content-Type line, '\n', then the body. The body is parsed with the boundary
// of that line when it has a valid one, else with a fixed one, so that junk
// in the first line does not keep the fuzzer away from the body parser.
// Checks what multipart.hpp promises: bounded part and header counts, part
// bodies that are views inside the body and never contain the delimiter,
// refusals that are bad_parameter with a message; no crash, hang or throw.
#include "topomatch/api/multipart.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

namespace {
void check(bool ok) {
  if (!ok) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const auto newline = input.find('\n');
  if (newline == std::string_view::npos) return 0;
  const std::string_view content_type = input.substr(0, newline);
  const std::string_view body = input.substr(newline + 1);

  const auto parsed_boundary = topomatch::api::multipart_boundary(content_type);
  if (parsed_boundary) check(!parsed_boundary->empty() && parsed_boundary->size() <= 70);
  const std::string boundary = parsed_boundary.value_or("XB");

  topomatch::api::MultipartLimits limits;
  limits.max_parts = 4;  // small, so that the limit paths are reached too
  limits.max_part_headers = 3;
  limits.max_header_line_bytes = 64;
  const auto parts = topomatch::api::multipart_parts(body, boundary, limits);
  if (!parts) {
    check(parts.error().code == topomatch::ErrorCode::bad_parameter);
    check(!parts.error().message.empty());
    return 0;
  }
  check(parts->size() <= limits.max_parts);
  const std::string delimiter = "\r\n--" + boundary;
  for (const auto& part : *parts) {
    check(part.body.empty() || (part.body.data() >= body.data() &&
                                part.body.data() + part.body.size() <= body.data() + body.size()));
    check(part.body.find(delimiter) == std::string_view::npos);
    check(part.name.size() <= limits.max_header_line_bytes);
    check(part.filename.size() <= limits.max_header_line_bytes);
  }
  return 0;
}
