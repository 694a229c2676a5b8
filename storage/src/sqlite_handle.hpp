// Small RAII layer over the SQLite C API used by store.cpp: a prepared
// statement that resets itself, and an IMMEDIATE transaction that rolls back
// unless committed. Private to storage/.
#pragma once

#include "topomatch/base/error.hpp"

#include <sqlite3.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace topomatch::storage::detail {

/// The Error for SQLite result code `rc`: database_busy when another
/// connection holds the lock past the busy timeout (SQLITE_BUSY, SQLITE_LOCKED:
/// worth a retry), database_error otherwise. The message names the context,
/// SQLite's own words and the result code ("put: database is locked
/// [SQLITE_BUSY]").
inline std::unexpected<Error> sqlite_error_code(int rc, std::string_view context, std::string_view message) {
  const int primary = rc & 0xff;
  const ErrorCode code = primary == SQLITE_BUSY || primary == SQLITE_LOCKED ? ErrorCode::database_busy
                         : primary == SQLITE_FULL                           ? ErrorCode::disk_full
                                                                            : ErrorCode::database_error;
  return make_error(code, std::string(context) + ": " + std::string(message) + " [" + sqlite3_errstr(rc) + ", code " +
                              std::to_string(rc) + "]");
}

/// sqlite_error_code for the last failure on `db`.
inline std::unexpected<Error> sqlite_error(sqlite3* db, std::string_view context) {
  if (db == nullptr) return make_error(ErrorCode::database_error, std::string(context) + ": out of memory");
  return sqlite_error_code(sqlite3_extended_errcode(db), context, sqlite3_errmsg(db));
}

/// A statement prepared once and reused; bind() values, step(), and reset()
/// happens on every `use()` so a statement never stays open across calls.
class Statement {
public:
  Statement() = default;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  Statement(Statement&& other) noexcept : stmt_(std::exchange(other.stmt_, nullptr)) {}
  Statement& operator=(Statement&& other) noexcept {
    std::swap(stmt_, other.stmt_);
    return *this;
  }
  ~Statement() { sqlite3_finalize(stmt_); }

  static Expected<Statement> prepare(sqlite3* db, std::string_view sql) {
    Statement s;
    if (sqlite3_prepare_v3(db, sql.data(), static_cast<int>(sql.size()), SQLITE_PREPARE_PERSISTENT, &s.stmt_,
                           nullptr) != SQLITE_OK) {
      return sqlite_error(db, "prepare");
    }
    return s;
  }

  sqlite3_stmt* get() const noexcept { return stmt_; }

private:
  sqlite3_stmt* stmt_ = nullptr;
};

/// Resets and clears the bindings of a statement when the scope ends, so that
/// no read transaction stays open and no stale value is bound next time.
class StatementUse {
public:
  explicit StatementUse(const Statement& s) noexcept : stmt_(s.get()) {}
  StatementUse(const StatementUse&) = delete;
  StatementUse& operator=(const StatementUse&) = delete;
  ~StatementUse() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }

  void bind(int i, std::int64_t v) noexcept { sqlite3_bind_int64(stmt_, i, v); }
  void bind(int i, std::string_view v) noexcept {
    sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
  }
  void bind(int i, const std::optional<std::string>& v) noexcept {
    if (v) bind(i, std::string_view(*v));
    else sqlite3_bind_null(stmt_, i);
  }
  void bind_blob(int i, std::string_view v) noexcept {
    // Zero-length blobs still bind as blobs (not NULL): a pointer is required.
    static const char empty = 0;
    sqlite3_bind_blob64(stmt_, i, v.empty() ? &empty : v.data(), v.size(), SQLITE_TRANSIENT);
  }

  /// SQLITE_ROW, SQLITE_DONE or an error code.
  int step() noexcept { return sqlite3_step(stmt_); }

  std::int64_t int64(int col) const noexcept { return sqlite3_column_int64(stmt_, col); }
  bool is_null(int col) const noexcept { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }
  std::string_view text(int col) const noexcept {
    const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, col));
    return p ? std::string_view(p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col))) : std::string_view();
  }
  std::string_view blob(int col) const noexcept {
    const auto* p = static_cast<const char*>(sqlite3_column_blob(stmt_, col));
    return p ? std::string_view(p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col))) : std::string_view();
  }

private:
  sqlite3_stmt* stmt_;
};

/// Runs SQL without results (DDL, PRAGMA, BEGIN/COMMIT).
inline Expected<void> execute(sqlite3* db, const char* sql) {
  char* message = nullptr;
  if (const int rc = sqlite3_exec(db, sql, nullptr, nullptr, &message); rc != SQLITE_OK) {
    std::string text = message != nullptr ? message : sqlite3_errmsg(db);
    sqlite3_free(message);
    return sqlite_error_code(sqlite3_extended_errcode(db) != SQLITE_OK ? sqlite3_extended_errcode(db) : rc,
                             std::string(sql).substr(0, 60), text);
  }
  return {};
}

/// BEGIN (IMMEDIATE for writers: the write lock is taken up front, so a busy
/// database fails at BEGIN within the busy timeout instead of deadlocking a
/// read-then-write); rolls back in the destructor unless committed.
class Transaction {
public:
  static Expected<Transaction> begin(sqlite3* db, bool write) {
    if (auto ok = execute(db, write ? "BEGIN IMMEDIATE" : "BEGIN DEFERRED"); !ok) return std::unexpected(ok.error());
    return Transaction(db);
  }
  Transaction(Transaction&& other) noexcept : db_(std::exchange(other.db_, nullptr)) {}
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  Transaction& operator=(Transaction&&) = delete;
  ~Transaction() {
    if (db_ != nullptr) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  Expected<void> commit() {
    auto ok = execute(db_, "COMMIT");
    if (ok) db_ = nullptr;
    return ok;
  }

private:
  explicit Transaction(sqlite3* db) noexcept : db_(db) {}
  sqlite3* db_;
};

}  // namespace topomatch::storage::detail
