#include "cli_run.hpp"
#include "ingest_fixtures.hpp"
#include "sqlite_inspect.hpp"
#include "test_support.hpp"
#include "topomatch/storage/store.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <fcntl.h>
#include <random>
#include <map>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

extern char** environ;

using namespace topomatch;
using namespace topomatch::testing;
namespace st = topomatch::storage;

namespace {


st::Store open_store(const std::filesystem::path& db) {
  auto s = st::Store::open(db);
  if (!s) FAIL("open " << db << ": " << s.error().message);
  return std::move(*s);
}

/// Starts `topomatch ARGS...` with stdout appended to `out` and stderr to /dev/null.
pid_t spawn_topomatch(const std::vector<std::string>& args, const std::filesystem::path& out) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  const std::string binary = topomatch_binary().string();
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(binary.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, binary.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  REQUIRE(rc == 0);
  return pid;
}

}  // namespace

TEST_CASE("ingest stores files, reports bad ones and skips what is stored", "[server][ingest]") {
  TempDir dir;
  auto files = generated_meshes(dir / "meshes", 6);
  write_file(dir / "meshes" / "broken.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n");
  write_file(dir / "labels.csv", "file,class\nmeshes/shape_0.off,egg\nmeshes/shape_1.off,ball\n");
  const auto db = dir / "models.db";

  auto first = run_topomatch(dir, "ingest --db " + quoted(db) + " --jobs 2 --labels " + quoted(dir / "labels.csv") +
                                      " " + quoted(dir / "meshes"));
  INFO(first.err);
  CHECK(first.exit_code == 1);  // one file failed; the batch still went on
  const auto committed = ingest_lines(first.out, "committed");
  CHECK(committed.size() == 6);
  const auto failed = ingest_lines(first.out, "failed");
  REQUIRE(failed.size() == 1);
  CHECK(failed[0][3].find("broken.off") != std::string::npos);
  CHECK(first.err.find("broken.off: parse_error") != std::string::npos);
  CHECK(first.err.find("6 ingested, 0 skipped (already stored), 1 failed") != std::string::npos);
  CHECK(first.err.find("/s") != std::string::npos);  // the progress line shows a rate

  {
    st::Store store = open_store(db);
    CHECK(store.count().value() == 6);
    for (const auto& row : committed) {
      REQUIRE(row.size() == 4);
      auto id = store.find_by_sha256(row[2]);
      REQUIRE(id);
      REQUIRE(id->has_value());
      CHECK(std::to_string(**id) == row[1]);
      auto record = store.get(**id);
      REQUIRE(record);
      CHECK(record->has_mesh);
      const std::string name = record->name;
      // Relative to the folder named on the command line: no server path a client could read.
      const auto metadata = nlohmann::json::parse(record->metadata);
      CHECK(metadata["source"] == "cli");
      CHECK(metadata["path"] == name);
      CHECK(record->metadata.find(dir.path().string()) == std::string::npos);
      if (name == "shape_0.off") CHECK(record->label == std::optional<std::string>("egg"));
      else if (name == "shape_1.off") CHECK(record->label == std::optional<std::string>("ball"));
      else CHECK_FALSE(record->label.has_value());
      auto d = store.descriptor(**id);
      REQUIRE(d);
      CHECK_FALSE(d->points.empty());
      CHECK(stored_d2(db, **id).has_value());
    }
  }

  auto again = run_topomatch(dir, "ingest --db " + quoted(db) + " " + quoted(files[0]) + " " + quoted(files[3]));
  INFO(again.err);
  CHECK(again.exit_code == 0);
  CHECK(ingest_lines(again.out, "committed").empty());
  CHECK(ingest_lines(again.out, "exists").size() == 2);
  CHECK(again.err.find("0 ingested, 2 skipped") != std::string::npos);
}

TEST_CASE("ingest --no-keep-mesh stores no mesh bytes and missing inputs are refused", "[server][ingest]") {
  TempDir dir;
  auto files = generated_meshes(dir / "meshes", 1);
  const auto db = dir / "models.db";
  auto run = run_topomatch(dir, "ingest --no-keep-mesh --db " + quoted(db) + " " + quoted(files[0]));
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  {
    st::Store store = open_store(db);
    CHECK_FALSE(store.mesh_bytes(1).value().has_value());
  }
  auto missing = run_topomatch(dir, "ingest --db " + quoted(db) + " " + quoted(dir / "nope"));
  CHECK(missing.exit_code == 1);
  CHECK(missing.err.find("io_error") != std::string::npos);
}

TEST_CASE("ingest DIR with a labels.csv beside the meshes says it is not read and how to read it", "[server][ingest]") {
  TempDir dir;
  auto files = generated_meshes(dir / "meshes", 2);
  write_file(dir / "meshes" / "labels.csv", "file,class\n" + files[0].filename().string() + ",creature\n" +
                                                files[1].filename().string() + ",creature\n");
  const auto db = dir / "models.db";
  const auto plain = run_topomatch(dir, "ingest --quiet --db " + quoted(db) + " " + quoted(dir / "meshes"));
  INFO(plain.err);
  REQUIRE(plain.exit_code == 0);
  CHECK(plain.err.find("labels.csv") != std::string::npos);
  CHECK(plain.err.find("--labels " + (dir / "meshes" / "labels.csv").string()) != std::string::npos);
  // Asked for, it labels and the hint is gone.
  const auto db2 = dir / "labelled.db";
  const auto labelled = run_topomatch(dir, "ingest --quiet --db " + quoted(db2) + " --labels " +
                                               quoted(dir / "meshes" / "labels.csv") + " " + quoted(dir / "meshes"));
  INFO(labelled.err);
  REQUIRE(labelled.exit_code == 0);
  CHECK(labelled.err.find("not read") == std::string::npos);
  st::Store store = open_store(db2);
  CHECK(store.get(1).value().label == std::optional<std::string>("creature"));
}

// The reliability test of the store: SIGKILL an ingest at random moments, at
// least 20 times; after each kill the database opens, passes integrity_check,
// and every model the killed run reported as committed is there and decodes.
TEST_CASE("a killed ingest never loses or damages what it reported committed", "[server][ingest][crash]") {
  TempDir dir;
  const auto files = generated_meshes(dir / "meshes", 48);
  const auto db = dir / "models.db";
  const auto out = dir / "ingest.out";
  std::mt19937 rng(20261214);
  std::map<std::string, std::string> committed;  // sha256 -> id, over all runs
  int kills = 0, runs = 0;
  std::size_t killed_with_commits = 0;
  // Kill delays are drawn from [0, window_ms). How long a batch takes depends on
  // the machine and its load, so a run that finishes before its kill shrinks the
  // window to that run's length, and one killed before its first commit widens
  // it: the kills keep landing inside the batch.
  int window_ms = 400;

  while (kills < 24 && runs < 120) {
    ++runs;
    const auto started = std::chrono::steady_clock::now();
    const pid_t pid = spawn_topomatch({"ingest", "--db", db.string(), "--jobs", "2", "--quiet", (dir / "meshes").string()}, out);
    // Kill anywhere from process start-up (before the schema exists) to deep
    // inside the batch.
    const int delay_ms = static_cast<int>(rng() % static_cast<unsigned>(window_ms));
    int status = 0;
    bool exited = false;
    while (std::chrono::steady_clock::now() - started < std::chrono::milliseconds(delay_ms)) {
      if (waitpid(pid, &status, WNOHANG) == pid) {
        exited = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    bool was_killed = false;
    if (exited) {
      const auto took = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - started);
      window_ms = std::max(20, static_cast<int>(took.count() * 9 / 10));
    } else {
      const bool sent = kill(pid, SIGKILL) == 0;
      REQUIRE(waitpid(pid, &status, 0) == pid);
      was_killed = sent && WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
    }
    if (was_killed) ++kills;

    const auto lines = ingest_lines(read_file(out), "committed");
    if (was_killed && !lines.empty()) ++killed_with_commits;
    // On a loaded machine start-up alone can outlast the window: a kill that
    // found nothing committed widens it, so that kills reach the batch too.
    if (was_killed && lines.empty()) window_ms = std::min(8000, window_ms * 3 / 2);
    for (const auto& row : lines) {
      REQUIRE(row.size() == 4);
      committed[row[2]] = row[1];
    }

    st::Store store = open_store(db);
    REQUIRE(integrity_check(db) == "ok");
    for (const auto& [sha, id] : committed) {
      auto found = store.find_by_sha256(sha);
      REQUIRE(found);
      INFO("run " << runs << " (killed after " << delay_ms << " ms): model " << id << " " << sha);
      REQUIRE(found->has_value());
      CHECK(std::to_string(**found) == id);
      auto d = store.descriptor(**found);
      REQUIRE(d);
      CHECK_FALSE(d->points.empty());
      REQUIRE(stored_d2(db, **found).has_value());
      REQUIRE(store.get(**found));
    }
    // Keep work for the next run once everything is in: remove a few models
    // (their files get re-ingested under new ids).
    if (store.count().value() >= files.size() - 4) {
      auto ids = store.ids().value();
      for (std::size_t r = 0; r < files.size() / 3 && !ids.empty(); ++r) {
        const std::size_t pick = rng() % ids.size();
        const auto record = store.get(ids[pick]).value();
        REQUIRE(store.remove(ids[pick]));
        committed.erase(record.sha256);  // deliberately gone, no longer expected
        ids.erase(ids.begin() + static_cast<std::ptrdiff_t>(pick));
      }
    }
  }
  CHECK(kills >= 20);
  // The kills must land while models are being committed, not only before.
  CHECK(killed_with_commits >= 5);
  INFO(committed.size() << " models reported committed over " << runs << " runs");
  CHECK(committed.size() >= 10);
}

TEST_CASE("ingest takes file names that are not UTF-8", "[server][ingest]") {
  // A file name is bytes: "bad\xff.off" once made the JSON metadata throw on a
  // worker thread (std::terminate, the whole batch lost).
  TempDir dir;
  auto files = generated_meshes(dir / "meshes", 3);
  std::filesystem::rename(files[2], dir / "meshes" / "bad\xff.off");
  const auto db = dir / "models.db";

  auto run = run_topomatch(dir, "ingest --quiet --db " + quoted(db) + " --jobs 2 " + quoted(dir / "meshes"));
  INFO(run.err);
  CHECK(run.exit_code == 0);
  CHECK(ingest_lines(run.out, "committed").size() == 3);
  CHECK(run.err.find("3 ingested, 0 skipped (already stored), 0 failed") != std::string::npos);
  st::Store store = open_store(db);
  CHECK(store.count().value() == 3);
}

TEST_CASE("ingest on a terminal never glues its progress line to a result line", "[server][ingest]") {
  if (std::system("command -v script >/dev/null 2>&1") != 0) {
    WARN("SKIPPED: no `script` (util-linux) to run ingest on a terminal");
    return;
  }
  TempDir dir;
  generated_meshes(dir / "meshes", 6);
  const auto transcript = dir / "terminal.txt";
  // `script` gives ingest a pseudo-terminal for stdout and stderr alike.
  const std::string command = "script -qec \"'" + topomatch_binary().string() + "' ingest --jobs 1 --db '" +
                              (dir / "models.db").string() + "' '" + (dir / "meshes").string() + "'\" /dev/null > '" +
                              transcript.string() + "' 2>&1";
  REQUIRE(std::system(command.c_str()) == 0);
  const std::string text = read_file(transcript);
  std::size_t committed = 0;
  for (std::size_t start = 0; start < text.size();) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string line = text.substr(start, end - start);
    start = end + 1;
    const auto at = line.find("committed\t");
    if (at == std::string::npos) continue;
    ++committed;
    // What the terminal shows on this line: the text after the last carriage
    // return, less the erase-line sequence, must be the result line alone.
    std::string shown = line.substr(line.rfind('\r', at) == std::string::npos ? 0 : line.rfind('\r', at) + 1);
    if (shown.starts_with("\x1b[K")) shown = shown.substr(3);
    INFO(line);
    CHECK(shown.starts_with("committed\t"));
  }
  CHECK(committed == 6);
  CHECK(text.find("ingest [") != std::string::npos);  // the progress line was drawn
}
