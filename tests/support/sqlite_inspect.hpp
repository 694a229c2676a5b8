// What tests read from a model database behind the Store's back, on their
// own SQLite connection: checks the product has no use for.
#pragma once

#include "topomatch/model/d2_descriptor.hpp"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace topomatch::testing {

/// PRAGMA integrity_check of the database file: "ok", or SQLite's list of
/// problems. Throws std::runtime_error when the file cannot be opened.
std::string integrity_check(const std::filesystem::path& db);

/// The stored D2 descriptor of a model, decoded; nullopt when the model has
/// none. Throws std::runtime_error when the file cannot be read or the blob
/// does not decode.
std::optional<D2Descriptor> stored_d2(const std::filesystem::path& db, std::int64_t id);

/// Runs SQL on the file (created when missing), as a tool behind the Store's
/// back would; throws std::runtime_error with SQLite's message on failure.
void exec_sql(const std::filesystem::path& db, const std::string& sql);
/// The first column of the first row of a query, as an integer.
std::int64_t query_int(const std::filesystem::path& db, const std::string& sql);

}  // namespace topomatch::testing
