// The framing rules a request head must meet before its body is read, checked
// on the raw bytes (RFC 9112 sections 5.2 and 6). Anything that two HTTP
// parsers could read as different message boundaries is refused, so that a
// proxy in front and this server never disagree on where a request ends.
// Safe on untrusted input.
#pragma once

#include "topomatch/base/error.hpp"

#include <optional>
#include <string_view>

namespace topomatch::api {

/// Why the request head `head` (the request line and header lines, each ended
/// by CRLF, without the empty line that closes the head) must be refused, or
/// nullopt when its framing is sound. Refused, as bad_parameter naming the
/// problem: obsolete line folding (a header line starting with a space or
/// tab), a CR or LF that is not part of a CRLF, whitespace between a field
/// name and its colon, a Transfer-Encoding other than exactly `chunked`
/// (gzip, identity, `gzip, chunked`, chunked twice or with parameters; this
/// server decodes no other coding), a Transfer-Encoding together with a
/// Content-Length, a Transfer-Encoding in an HTTP/1.0 request, an HTTP/1.1
/// request without Host, two Host headers and two Authorization headers.
std::optional<Error> framing_error(std::string_view head);

/// framing_error's refusal of a LF not preceded by CR, for the part of a head
/// received so far: a head of LF-only lines is refused at its first line
/// instead of waiting for a CRLF CRLF that never comes.
std::optional<Error> bare_lf_error(std::string_view bytes);

}  // namespace topomatch::api
