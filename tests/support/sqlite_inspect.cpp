#include "sqlite_inspect.hpp"

#include "topomatch/storage/blob.hpp"

#include <sqlite3.h>

#include <memory>
#include <stdexcept>

namespace topomatch::testing {
namespace {

using Db = std::unique_ptr<sqlite3, decltype(&sqlite3_close)>;
using Statement = std::unique_ptr<sqlite3_stmt, decltype(&sqlite3_finalize)>;

Db open_read_only(const std::filesystem::path& path) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.string().c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    const std::string message = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw std::runtime_error("cannot open " + path.string() + ": " + message);
  }
  return Db(db, &sqlite3_close);
}

Statement prepare(sqlite3* db, const char* sql) {
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db, sql, -1, &s, nullptr) != SQLITE_OK)
    throw std::runtime_error(std::string("prepare: ") + sqlite3_errmsg(db));
  return Statement(s, &sqlite3_finalize);
}

}  // namespace

std::string integrity_check(const std::filesystem::path& path) {
  Db db = open_read_only(path);
  Statement s = prepare(db.get(), "PRAGMA integrity_check");
  std::string out;
  while (sqlite3_step(s.get()) == SQLITE_ROW) {
    if (!out.empty()) out += "\n";
    out += reinterpret_cast<const char*>(sqlite3_column_text(s.get(), 0));
  }
  return out;
}

std::optional<D2Descriptor> stored_d2(const std::filesystem::path& path, std::int64_t id) {
  Db db = open_read_only(path);
  Statement s = prepare(db.get(), "SELECT blob FROM descriptors WHERE model_id = ?1 AND method = 'd2'");
  sqlite3_bind_int64(s.get(), 1, id);
  const int rc = sqlite3_step(s.get());
  if (rc == SQLITE_DONE) return std::nullopt;
  if (rc != SQLITE_ROW) throw std::runtime_error(std::string("read d2: ") + sqlite3_errmsg(db.get()));
  const auto* bytes = static_cast<const char*>(sqlite3_column_blob(s.get(), 0));
  const auto size = static_cast<std::size_t>(sqlite3_column_bytes(s.get(), 0));
  auto d2 = storage::decode_d2(std::string_view(bytes ? bytes : "", size));
  if (!d2) throw std::runtime_error("model " + std::to_string(id) + ": " + d2.error().message);
  return std::move(*d2);
}

void exec_sql(const std::filesystem::path& path, const std::string& sql) {
  sqlite3* raw = nullptr;
  if (sqlite3_open(path.string().c_str(), &raw) != SQLITE_OK) {
    sqlite3_close(raw);
    throw std::runtime_error("cannot open " + path.string());
  }
  Db db(raw, &sqlite3_close);
  char* error = nullptr;
  if (sqlite3_exec(db.get(), sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string message = error ? error : "unknown error";
    sqlite3_free(error);
    throw std::runtime_error("exec: " + message);
  }
}

std::int64_t query_int(const std::filesystem::path& path, const std::string& sql) {
  Db db = open_read_only(path);
  Statement st = prepare(db.get(), sql.c_str());
  if (sqlite3_step(st.get()) != SQLITE_ROW) throw std::runtime_error("no row: " + sql);
  return sqlite3_column_int64(st.get(), 0);
}

}  // namespace topomatch::testing
