// `topomatch search QUERY --db models.db`: rank a query mesh against a stored
// index (issue 5) instead of a list of files. cmd_search.cpp calls this when
// --db is given.
#pragma once

#include "topomatch/read_options.hpp"
#include "topomatch/similarity.hpp"

#include <cstddef>
#include <filesystem>
#include <string>

namespace topomatch::cli {

struct DbSearchArgs {
  std::filesystem::path query;  ///< the query mesh file
  std::filesystem::path db;     ///< an existing database (opened read-only, never created)
  std::size_t k = 10;           ///< results; 0 = all
  MatchOptions match;
  std::string method = "topo";  ///< "topo" or "d2"
  bool json = false;
  ReadOptions read;             ///< limits and cleaning for reading the query
};

/// Extracts the query, loads the database's snapshot and prints the ranking
/// (a table, or JSON with id, name, label and scores per hit). Returns the exit
/// code: 0, or 1 after one refusal line on stderr (unreadable query, missing
/// or unreadable database).
int run_search_db(const DbSearchArgs& args);

}  // namespace topomatch::cli
