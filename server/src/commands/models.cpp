#include "models.hpp"

#include "app/existing_database.hpp"
#include "app/refuse.hpp"
#include "topomatch/api/json_model_summary.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <string>
#include <string_view>
#include <vector>

namespace topomatch::cli {

namespace st = topomatch::storage;

namespace {
/// The length of the UTF-8 sequence at the start of `s` and its code point,
/// or 0 when the bytes there are not one (a stray or overlong byte).
std::size_t utf8_sequence(std::string_view s, char32_t& code) {
  const auto b = [&](std::size_t i) { return static_cast<unsigned char>(s[i]); };
  const std::size_t n = b(0) < 0x80 ? 1 : (b(0) >> 5) == 0x6 ? 2 : (b(0) >> 4) == 0xe ? 3 : (b(0) >> 3) == 0x1e ? 4 : 0;
  if (n == 0 || n > s.size()) return 0;
  code = n == 1 ? b(0) : b(0) & (0x7f >> n);
  for (std::size_t i = 1; i < n; ++i) {
    if ((b(i) >> 6) != 0x2) return 0;
    code = (code << 6) | (b(i) & 0x3f);
  }
  static constexpr char32_t smallest[] = {0, 0, 0x80, 0x800, 0x10000};
  if (code < smallest[n] || code > 0x10ffff || (code >= 0xd800 && code <= 0xdfff)) return 0;
  return n;
}

/// `text` safe to print on a terminal: control characters (C0 such as CR,
/// LF and ESC, DEL, and the C1 range, which some terminals obey when UTF-8
/// encoded) and bytes that are not UTF-8 become \xNN (\u00NN for an encoded
/// C1), and a backslash becomes \\, so that a name can neither move the cursor
/// nor send an escape sequence, and the escaped form is unambiguous.
std::string printable(std::string_view text) {
  static constexpr char hex[] = "0123456789abcdef";
  const auto escaped = [](const char* prefix, unsigned value) {
    return std::string(prefix) + hex[(value >> 4) & 15] + hex[value & 15];
  };
  std::string out;
  out.reserve(text.size());
  while (!text.empty()) {
    char32_t code = 0;
    const std::size_t n = utf8_sequence(text, code);
    if (n == 0) {
      out += escaped("\\x", static_cast<unsigned char>(text[0]));
      text.remove_prefix(1);
      continue;
    }
    if (code == U'\\') out += "\\\\";
    else if (code < 0x20 || code == 0x7f) out += escaped("\\x", static_cast<unsigned>(code));
    else if (code >= 0x80 && code < 0xa0) out += escaped("\\u00", static_cast<unsigned>(code));
    else out.append(text.substr(0, n));
    text.remove_prefix(n);
  }
  return out;
}
}  // namespace

int run_models(const ModelsArgs& args) {
  auto store = existing_store(args.db, true);
  if (!store) return refuse(args.db, store.error());
  // Without --limit, page through everything.
  std::vector<st::ModelSummary> models;
  std::uint64_t total = 0;
  st::ModelQuery query;
  query.label = args.label;
  query.offset = args.offset;
  query.after = args.after;
  for (;;) {
    const std::uint64_t wanted = args.limit == 0 ? st::ModelQuery::max_page_size
                                                 : std::min<std::uint64_t>(st::ModelQuery::max_page_size,
                                                                           args.limit - models.size());
    query.limit = wanted;
    auto page = store->list(query);
    if (!page) return refuse(args.db, page.error());
    total = page->total;
    models.insert(models.end(), page->models.begin(), page->models.end());
    // The next page by cursor: deep pages cost no more than the first.
    if (!page->models.empty()) query.after = page->models.back().id;
    query.offset = 0;
    if (page->models.size() < wanted || (args.limit != 0 && models.size() >= args.limit)) break;
  }
  if (args.json) {
    nlohmann::json j;
    j["total"] = total;
    j["offset"] = args.offset;
    auto& list = j["models"] = nlohmann::json::array();
    for (const auto& m : models) list.push_back(api::summary_json(m));
    // Names and paths are bytes, not necessarily UTF-8: replace, never throw.
    std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    return 0;
  }
  std::printf("%-6s  %-12s  %8s  %8s  %-24s  %s\n", "id", "label", "vertices", "faces", "created", "name");
  for (const auto& m : models) {
    std::printf("%-6lld  %-12s  %8llu  %8llu  %-24s  %s\n", static_cast<long long>(m.id),
                printable(m.label.value_or("-")).c_str(), static_cast<unsigned long long>(m.vertices),
                static_cast<unsigned long long>(m.faces), printable(m.created).c_str(), printable(m.name).c_str());
  }
  std::fprintf(stderr, "%zu of %llu models\n", models.size(), static_cast<unsigned long long>(total));
  return 0;
}

}  // namespace topomatch::cli
