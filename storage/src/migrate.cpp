// The schema of a Store's file: a new database is created as version 1 plus
// every migration (schema.hpp); an older one gets the migrations it lacks,
// in order, in one write transaction, so that a crash leaves it at its old
// version or the current one, never in between.
#include "store_impl.hpp"

#include "topomatch/storage/schema.hpp"

#include <vector>

namespace topomatch::storage {

static_assert(Store::schema_version == schema::current_version);

Expected<void> Store::Impl::create_or_migrate() {
  auto version = user_version();
  if (!version) return std::unexpected(version.error());
  if (*version == schema_version) return {};
  if (*version > schema_version) {
    return make_error(ErrorCode::database_error, "database schema version " + std::to_string(*version) +
                                                     " is newer than this build's " + std::to_string(schema_version));
  }
  if (options.read_only) {
    return make_error(ErrorCode::database_error, "database schema version " + std::to_string(*version) +
                                                     " needs a migration; open it once read-write");
  }
  auto tx = Transaction::begin(db, true);
  if (!tx) return std::unexpected(tx.error());
  // Another process may have migrated between the check and the lock.
  version = user_version();
  if (!version) return std::unexpected(version.error());
  if (*version == schema_version) return tx->commit();
  if (*version < 0) return make_error(ErrorCode::database_error, "unknown database schema version " + std::to_string(*version));
  const int from = *version;
  if (from == 0)
    if (auto ok = execute(db, std::string(schema::v1).c_str()); !ok) return ok;
  for (const schema::Migration& m : schema::migrations)
    if (m.version > std::max(from, 1))
      if (auto ok = execute(db, std::string(m.sql).c_str()); !ok) return ok;
  if (from == 1)
    if (auto ok = derive_ranking_of_v1(); !ok) return ok;
  return tx->commit();
}

Expected<void> Store::Impl::derive_ranking_of_v1() {
  // A topo blob that fails validation gets no ranking row: that model is
  // reported as corrupt when read, rather than failing the whole migration.
  auto rows = Statement::prepare(db,
                                 "SELECT t.model_id, t.format_version, t.blob, d.blob FROM descriptors AS t "
                                 "LEFT JOIN descriptors AS d ON d.model_id = t.model_id AND d.method = 'd2' "
                                 "WHERE t.method = 'topo'");
  if (!rows) return std::unexpected(rows.error());
  std::vector<std::pair<ModelId, RankingRow>> derived;
  {
    StatementUse use(*rows);
    int rc;
    while ((rc = use.step()) == SQLITE_ROW) {
      auto topo = decode_descriptor(use.blob(2));
      if (!topo) continue;
      RankingRow row{static_cast<std::uint32_t>(use.int64(1)), encode_signature(signature(*topo)), std::nullopt,
                     std::nullopt, std::nullopt};
      if (!use.is_null(3)) row.d2 = std::string(use.blob(3));
      derived.emplace_back(use.int64(0), std::move(row));
    }
    if (rc != SQLITE_DONE) return sqlite_error(db, "migrate v1");
  }
  if (auto ok = prepare_all(); !ok) return ok;
  for (const auto& [id, row] : derived)
    if (auto ok = write_ranking(id, row); !ok) return ok;
  return {};
}

}  // namespace topomatch::storage
