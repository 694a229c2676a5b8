// libFuzzer target for the storage blob decoders (storage/blob.hpp), which
// read bytes from the SQLite file and the evaluation cache: a damaged or
// hostile file must give corrupt_record, never a crash or a huge allocation.
// The first byte picks the decoder. Oracle: every blob a decoder accepts
// encodes back to exactly the same bytes (the layout has one encoding per
// value), and a refusal is corrupt_record with a message.
#include "topomatch/storage/blob.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

namespace {
void check(bool ok) {
  if (!ok) std::abort();
}

template <class T>
void check_refusal(const topomatch::Expected<T>& result) {
  if (!result) check(result.error().code == topomatch::ErrorCode::corrupt_record && !result.error().message.empty());
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace topomatch::storage;
  if (size == 0) return 0;
  const std::string_view blob(reinterpret_cast<const char*>(data) + 1, size - 1);
  switch (data[0] % 5) {
    case 0: {
      const auto d = decode_descriptor(blob);
      check_refusal(d);
      if (d) check(encode_descriptor(*d) == blob);
      break;
    }
    case 1: {
      const auto o = decode_descriptor_options(blob);
      check_refusal(o);
      if (o) check(blob.size() >= descriptor_options_head_bytes);
      break;
    }
    case 2: {
      const auto d2 = decode_d2(blob);
      check_refusal(d2);
      if (d2) check(!d2->histogram.empty() && encode_d2(*d2) == blob);
      break;
    }
    case 3: {
      const auto s = decode_signature(blob);
      check_refusal(s);
      if (s) {
        check(s->maxima.size() == s->maxima_points.size() * (std::size_t{s->bands} + 1));
        check(s->saddles.size() == s->saddle_points.size() * (std::size_t{s->bands} + 1));
        check(encode_signature(*s) == blob);
      }
      break;
    }
    default: {
      const auto r = decode_mesh_report(blob);
      check_refusal(r);
      if (r) check(encode_mesh_report(*r) == blob);
      break;
    }
  }
  return 0;
}
