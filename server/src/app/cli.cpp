// Every subcommand's flags, bound to the argument structs of commands/. The
// one translation unit that knows CLI11: the commands themselves are plain
// functions of their arguments.
#include "cli.hpp"

#include "commands/check.hpp"
#include "commands/describe.hpp"
#include "commands/eval.hpp"
#include "commands/generate.hpp"
#include "commands/ingest.hpp"
#include "commands/models.hpp"
#include "commands/reindex.hpp"
#include "commands/remove.hpp"
#include "commands/search.hpp"
#include "commands/serve.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdint>
#include <exception>
#include <iostream>
#include <memory>

namespace topomatch::cli {
namespace {

/// --max-bytes, --max-vertices, --max-faces and --single-component, bound to
/// `options` (the defaults shown in --help are ReadOptions').
void add_read_options(CLI::App& command, ReadOptions& options) {
  command.add_option("--max-bytes", options.max_bytes, "refuse inputs larger than this many bytes")
      ->capture_default_str();
  command.add_option("--max-vertices", options.max_vertices, "refuse meshes with more vertices, as read or after repair")
      ->capture_default_str();
  command.add_option("--max-faces", options.max_faces, "refuse meshes with more faces, as read or after repair")
      ->capture_default_str();
  command.add_flag_callback(
      "--single-component", [&options] { options.keep_largest_component = false; },
      "refuse meshes with several connected components instead of keeping the largest");
}

/// The extraction thresholds --plain-lsd, --bands, --min-branch-length and
/// --min-branch-area (defaults: DescriptorOptions').
void add_descriptor_options(CLI::App& command, DescriptorOptions& options) {
  command.add_flag_callback(
      "--plain-lsd", [&options] { options.depth_first_check = false; },
      "plain Level Set Diagram, without the depth-first check (Table 3)");
  command.add_option("--bands", options.bands, "n, the dimension of the curvature vector V(t)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  command.add_option("--min-branch-length", options.min_branch_length,
                     "depth-first check: a protrusion must reach this fraction of the diameter beyond its saddle")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  command.add_option("--min-branch-area", options.min_branch_area,
                     "depth-first check: and hold this fraction of the surface area")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
}

/// --wt and --ws (W_t, W_s of section 4, each in [0, 1]): the same names as
/// the HTTP API's wt and ws parameters.
void add_match_options(CLI::App& command, MatchOptions& options) {
  command.add_option("--wt", options.wt, "W_t: weight of G_norm against curvature in Sim_tp")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  command.add_option("--ws", options.ws, "W_s: weight of saddles against maxima in Sim_model")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
}

/// A duration flag in milliseconds, with its environment variable, whose
/// default is what `value` holds.
void add_milliseconds(CLI::App& command, const std::string& flag, std::chrono::milliseconds& value,
                      const std::string& description, const std::string& env, std::int64_t min = 1) {
  command
      .add_option_function<std::int64_t>(
          flag, [&value](const std::int64_t& ms) { value = std::chrono::milliseconds(ms); }, description)
      ->envname(env)
      ->check(CLI::Range(min, std::int64_t{3'600'000}))
      ->default_str(std::to_string(value.count()));
}

/// The command's exit code once its callback has run.
int& exit_code() {
  static int code = 0;
  return code;
}

void add_check(CLI::App& app) {
  auto args = std::make_shared<CheckArgs>();
  auto* cmd = app.add_subcommand("check", "read, repair and validate a mesh file (OFF, OBJ, PLY, STL); exit 1 if unusable");
  cmd->add_option("mesh", args->mesh, "mesh file")->required();
  cmd->add_flag("--json", args->json, "print the report as JSON");
  add_read_options(*cmd, args->read);
  cmd->callback([args] { exit_code() = run_check(*args); });
}

void add_generate(CLI::App& app) {
  auto args = std::make_shared<GenerateArgs>();
  auto* cmd = app.add_subcommand("generate", "write a generated shape with known topology and feature points");
  cmd->add_option("--shape", args->shape, "sphere, ellipsoid, torus, double_torus or creature")->capture_default_str();
  cmd->add_option("--limbs", args->limbs, "creature: number of limbs, 1..8")->type_name("INT")->capture_default_str();
  cmd->add_option("--species", args->species, "creature: limb length/thickness family, 0..5")->type_name("INT")->capture_default_str();
  cmd->add_option("--pose", args->pose, "creature: joint angles, any integer")->type_name("INT")->capture_default_str();
  cmd->add_option("--vertices", args->vertices, "target vertex count (within 10%), 500..2000000")
      ->type_name("INT")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "extra variation; equal options give equal files")->type_name("INT")->capture_default_str();
  cmd->add_option("-o,--output", args->output, "mesh file to write (.off, .obj, .ply, .stl)");
  cmd->add_option("--truth", args->truth, "also write the ground truth (tips, junctions, genus) as JSON");
  cmd->callback([args] { exit_code() = run_generate(*args); });
}

void add_describe(CLI::App& app) {
  auto args = std::make_shared<DescribeArgs>();
  auto* cmd = app.add_subcommand("describe", "extract the topological-point descriptor of a mesh (paper section 3)");
  cmd->add_option("mesh", args->mesh, "mesh file (OFF, OBJ, PLY, STL)")->required();
  cmd->add_flag("--json", args->json, "print the descriptor as one JSON object");
  add_descriptor_options(*cmd, args->descriptor);
  cmd->add_flag_callback(
      "--exact-gsum", [args] { args->descriptor.g_sum = GSumMode::exact; },
      "min and max of G over every vertex (slow; for checking)");
  cmd->add_option("--threads", args->execution.threads, "worker threads; 0 = one below 20k vertices, else all cores up to 8")
      ->capture_default_str();
  cmd->add_option("--export", args->export_ply, "also write the vertices as a coloured PLY point set (red maxima, blue saddles)");
  add_read_options(*cmd, args->read);
  cmd->callback([args] { exit_code() = run_describe(*args); });
}

void add_search(CLI::App& app) {
  auto args = std::make_shared<SearchArgs>();
  auto* cmd = app.add_subcommand("search", "Rank mesh files by similarity to a query mesh");
  cmd->add_option("query", args->query, "The query mesh (OFF, OBJ, PLY, STL)")->required();
  cmd->add_option("targets", args->targets,
                  "Mesh files and folders of mesh files to rank (or --db). The query itself is left out: a "
                  "target that is the same file (another path, a symlink or a hard link to it) or has the same "
                  "content (SHA-256 of the bytes equal to the query's) is not ranked");
  cmd->add_option("--db", args->db,
                  "Rank the models of this database instead of target files (all of them: a stored copy of "
                  "the query is ranked too)");
  cmd->add_option("-k", args->k, "Results shown; 0 = all")->capture_default_str();
  add_match_options(*cmd, args->match);
  cmd->add_option("--method", args->method,
                  "spectral (the default), paper (Tam, Lau & Ngo; topo is its old name), shapedna or d2 (baselines)")
      ->check(CLI::IsMember({"spectral", "paper", "topo", "shapedna", "d2"}))
      ->capture_default_str();
  cmd->add_flag("--json", args->json, "Print the results as JSON");
  cmd->add_flag("--exact", args->exact, "--db: rank every stored model, not the prefilter's candidates");
  cmd->add_flag("--no-expansion", args->no_expansion,
                "Spectral method: rank by the query alone, without query expansion by its nearest model");
  cmd->add_flag("--no-shape", args->no_shape,
                "Spectral method: rank by the spectral terms alone, without the gated shape term");
  cmd->add_flag("--no-diffusion", args->no_diffusion,
                "Spectral method, --db: rank by the query alone, without the collection's graph (diffusion)");
  cmd->add_option("--candidates", args->candidates, "--db: candidates the prefilter gives to re-rank exactly")
      ->check(CLI::Range(std::size_t{10}, std::size_t{10000}));
  cmd->add_option("--jobs", args->jobs, "Files extracted at the same time")->check(CLI::Range(1u, 256u))->capture_default_str();
  add_read_options(*cmd, args->read);
  cmd->callback([args] { exit_code() = run_search(*args); });
}

void add_eval(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  auto& settings = args->settings;
  auto* cmd = app.add_subcommand("eval", "Retrieval quality of topomatch's methods and the baselines on a labelled collection");
  cmd->add_option("dir", settings.dir, "Folder the labels' `file` paths are relative to")->required();
  cmd->add_option("--labels", settings.labels, "CSV with a header: file,<class column>,...")->required();
  cmd->add_option("--class-column", settings.class_column, "Column holding the class")->capture_default_str();
  cmd->add_option_function<std::vector<std::string>>(
         "--method",
         [args](const std::vector<std::string>& names) {
           args->settings.methods.clear();
           for (const auto& name : names) args->settings.methods.push_back(*method_from_name(name));
         },
         "Methods to compare: spectral, paper (or topo), shapedna, d2")
      ->delimiter(',')
      ->check(CLI::IsMember({"spectral", "paper", "topo", "shapedna", "d2"}))
      ->default_str("spectral,paper,shapedna,d2");
  cmd->add_option_function<std::string>(
         "--protocol", [args](const std::string& p) { args->settings.paper_protocol = p == "paper"; },
         "plain: the files; paper: each file plus its 7 variants (section 5)")
      ->check(CLI::IsMember({"plain", "paper"}))
      ->default_str("plain");
  cmd->add_option("--variants", args->variants, "Paper protocol: only these variants (comma-separated; default the paper's seven; scale3 and remesh on request)")
      ->delimiter(',');
  add_match_options(*cmd, settings.match);
  cmd->add_option("--spectral-terms", args->spectral_terms,
                  "Spectral method: rank by these terms only (spectrum, shapedna, hks, points, shape; default the first three, with the shape term through its gate)")
      ->delimiter(',')
      ->check(CLI::IsMember({"spectrum", "shapedna", "hks", "points", "shape"}));
  cmd->add_flag_callback(
      "--no-expansion", [args] { args->settings.spectral.expand = false; },
      "Spectral method: rank by each query alone, without query expansion by its nearest model");
  cmd->add_flag_callback(
      "--no-shape", [args] { args->settings.spectral.shape = false; },
      "Spectral method: rank by the spectral terms alone, without the gated shape term");
  cmd->add_flag_callback(
      "--no-diffusion", [args] { args->settings.spectral.diffuse = false; },
      "Spectral method: rank by each query alone, without the collection's graph (diffusion)");
  cmd->add_option_function<std::string>(
         "--queries", [args](const std::string& q) { args->settings.spectral.upload_queries = q == "upload"; },
         "stored: every model a query with the others stored (SHREC); upload: each query taken out of the collection and its graph first, as an upload")
      ->check(CLI::IsMember({"stored", "upload"}))
      ->default_str("stored");
  auto* calibrate = cmd->add_flag("--calibrate", settings.spectral.calibrate,
                                  "Spectral method: rank with the constants measured on this collection");
  cmd->add_option("--calibration", args->calibration,
                  "Spectral method: rank with the constants of another run (its metrics.json)")
      ->check(CLI::ExistingFile)
      ->excludes(calibrate);
  cmd->add_option("--out", args->out, "Folder for metrics.json, metrics.csv and pr.svg")->capture_default_str();
  cmd->add_option("--cache", args->cache, "Extraction cache folder (default $XDG_CACHE_HOME/topomatch/eval)");
  cmd->add_option("--title", args->title, "Title of pr.svg (default: the labels file's name)");
  cmd->add_flag("--no-cache", args->no_cache, "Extract everything, read and write no cache");
  cmd->add_option("--jobs", settings.features.jobs, "Files extracted at the same time")
      ->check(CLI::Range(1u, 256u))
      ->capture_default_str();
  add_descriptor_options(*cmd, settings.features.analyze.descriptor);
  add_read_options(*cmd, settings.features.analyze.read);
  cmd->callback([args] { exit_code() = run_eval(*args); });
}

void add_ingest(CLI::App& app) {
  auto args = std::make_shared<IngestArgs>();
  auto* cmd = app.add_subcommand("ingest", "Store mesh files (and folders of them) in a model database");
  cmd->add_option("--db", args->db, "The database file (created when missing)")->required();
  cmd->add_option("paths", args->inputs, "Mesh files, and folders searched recursively for mesh files")->required();
  cmd->add_option("--labels", args->labels,
                  "CSV with a header row naming a `file` column (relative to the CSV's folder) and a class "
                  "column; may be given several times")
      ->allow_extra_args(false)
      ->check(CLI::ExistingFile);
  cmd->add_option("--label-column", args->label_column, "The class column of --labels")->capture_default_str();
  cmd->add_option("--jobs", args->jobs, "Files extracted at the same time")->check(CLI::Range(1u, 256u))->capture_default_str();
  cmd->add_flag("--no-keep-mesh", args->no_keep_mesh, "Do not store the mesh bytes (reindex then cannot rebuild)");
  cmd->add_flag("--quiet", args->quiet, "No progress line");
  add_read_options(*cmd, args->read);
  cmd->callback([args] { exit_code() = run_ingest(*args); });
}

void add_models(CLI::App& app) {
  auto args = std::make_shared<ModelsArgs>();
  auto* cmd = app.add_subcommand("models", "List the models of a database");
  cmd->add_option("--db", args->db, "The database file")->required();
  cmd->add_option("--label", args->label, "Only models with this class label");
  cmd->add_option("--offset", args->offset, "Skip this many models (in id order)")->capture_default_str();
  cmd->add_option("--after", args->after, "Only models with an id above this one (a cursor: fast however deep)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--limit", args->limit, "Show at most this many; 0 = all")->capture_default_str();
  cmd->add_flag("--json", args->json, "Print JSON: {total, offset, models: [...]}");
  cmd->callback([args] { exit_code() = run_models(*args); });
}

void add_remove(CLI::App& app) {
  auto args = std::make_shared<RemoveArgs>();
  auto* cmd = app.add_subcommand("remove", "Delete models (with their descriptors and mesh bytes) by id");
  cmd->add_option("--db", args->db, "The database file")->required();
  cmd->add_option("ids", args->ids, "Model ids, as `topomatch models` shows them")->required();
  cmd->callback([args] { exit_code() = run_remove(*args); });
}

void add_reindex(CLI::App& app) {
  auto args = std::make_shared<ReindexArgs>();
  auto* cmd = app.add_subcommand("reindex", "Rebuild stored descriptors from the stored mesh bytes");
  cmd->add_option("--db", args->db, "The database file")->required();
  cmd->add_option("--jobs", args->jobs, "Models extracted at the same time")->check(CLI::Range(1u, 256u))->capture_default_str();
  cmd->add_flag("--force", args->force, "Rebuild every model, not only those of an older format or other options");
  cmd->add_option("--bands", args->descriptor.bands, "n, the dimension of the curvature vector V(t)")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  cmd->add_flag_callback(
      "--plain-lsd", [args] { args->descriptor.depth_first_check = false; },
      "Plain LSD without the depth-first check (Table 3), as in describe and eval");
  cmd->add_flag("--quiet", args->quiet, "No progress line");
  cmd->callback([args] { exit_code() = run_reindex(*args); });
}

void add_prefilter_options(CLI::App& cmd, index::PrefilterOptions& prefilter) {
  cmd.add_flag("!--no-prefilter", prefilter.enabled,
               "Rank every model for every search instead of re-ranking the prefilter's candidates (docs/scaling.md)")
      ->envname("TOPOMATCH_PREFILTER");
  cmd.add_option("--candidates", prefilter.candidates, "Candidates the prefilter gives a search to re-rank exactly")
      ->envname("TOPOMATCH_CANDIDATES")
      ->check(CLI::Range(std::size_t{10}, std::size_t{10000}))
      ->capture_default_str();
  cmd.add_option("--prefilter-min-models", prefilter.min_models,
                 "Below this many models every search ranks them all")
      ->envname("TOPOMATCH_PREFILTER_MIN_MODELS")
      ->capture_default_str();
}

void add_serve(CLI::App& app) {
  auto args = std::make_shared<ServeArgs>();
  http::ServeConfig& config = args->config;
  api::ServiceOptions& service = args->service;
  auto* cmd = app.add_subcommand("serve", "Serve the HTTP/JSON retrieval API (docs/api.md)");
  cmd->add_option("--db", args->db, "SQLite model index")->envname("TOPOMATCH_DB")->required();
  cmd->add_flag("--create", args->create, "Create the database when it is missing (otherwise a missing one is refused)")
      ->envname("TOPOMATCH_CREATE");
  cmd->add_option("--host", config.host, "IP address to listen on")->envname("TOPOMATCH_HOST")->capture_default_str();
  cmd->add_option("--port", config.port, "TCP port; 0 picks a free one (logged at start)")
      ->envname("TOPOMATCH_PORT")
      ->capture_default_str();
  cmd->add_option("--threads", config.workers, "worker threads for extraction and ranking (0 = all cores)")
      ->envname("TOPOMATCH_THREADS")
      ->capture_default_str();
  cmd->add_option("--fast-workers", config.fast_workers,
                  "threads beside --threads for requests that read no mesh (searches by stored id), which then never wait behind uploads")
      ->envname("TOPOMATCH_FAST_WORKERS")
      ->check(CLI::Range(0, 64))
      ->capture_default_str();
  cmd->add_option("--io-threads", config.io_threads, "threads for sockets and cheap endpoints")
      ->envname("TOPOMATCH_IO_THREADS")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_option("--queue", config.queue_capacity, "heavy requests that may wait for a worker; more get 503")
      ->envname("TOPOMATCH_QUEUE")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--admin-token-file", args->admin_token_file, "file holding the admin bearer token")
      ->envname("TOPOMATCH_ADMIN_TOKEN_FILE");
  cmd->add_option("--max-body-memory", config.max_body_memory,
                  "bytes of request bodies held at once over all connections; a body past it is 503 before it is read")
      ->envname("TOPOMATCH_MAX_BODY_MEMORY")
      ->check(CLI::Range(std::size_t{1} << 16, std::size_t{1} << 40))
      ->capture_default_str();
  cmd->add_option("--max-body-bytes", service.max_body_bytes, "largest request body")
      ->envname("TOPOMATCH_MAX_BODY_BYTES")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 32))
      ->capture_default_str();
  cmd->add_option("--max-vertices", service.analyze.read.max_vertices, "largest uploaded mesh, vertices")
      ->envname("TOPOMATCH_MAX_VERTICES")
      ->capture_default_str();
  cmd->add_option("--max-faces", service.analyze.read.max_faces, "largest uploaded mesh, faces")
      ->envname("TOPOMATCH_MAX_FACES")
      ->capture_default_str();
  cmd->add_option("--max-query-vertices", service.max_query_vertices,
                  "largest mesh sent to search, describe or mesh (never stored), vertices")
      ->envname("TOPOMATCH_MAX_QUERY_VERTICES")
      ->capture_default_str();
  cmd->add_option("--max-query-faces", service.max_query_faces,
                  "largest mesh sent to search, describe or mesh (never stored), faces")
      ->envname("TOPOMATCH_MAX_QUERY_FACES")
      ->capture_default_str();
  cmd->add_option("--query-simplify-vertices", service.query_simplify_vertices,
                  "a query mesh with more vertices is simplified to this many before extraction (0 = never)")
      ->envname("TOPOMATCH_QUERY_SIMPLIFY_VERTICES")
      ->capture_default_str();
  add_milliseconds(*cmd, "--query-cpu-ms", service.query_cpu_budget,
                   "CPU time one search or describe extraction may take; then 422 (0 = no limit)",
                   "TOPOMATCH_QUERY_CPU_MS", 0);
  cmd->add_option("--max-connections", config.max_connections,
                  "client connections open at once (0 = the descriptor limit less a quarter, at least 32)")
      ->envname("TOPOMATCH_MAX_CONNECTIONS")
      ->capture_default_str();
  cmd->add_option("--display-cache-bytes", service.display_cache_bytes,
                  "display meshes of stored models kept in memory (GET /models/{id}/mesh); 0 = none")
      ->envname("TOPOMATCH_DISPLAY_CACHE_BYTES")
      ->capture_default_str();
  cmd->add_option("--extract-threads", service.extraction.threads,
                  "threads inside one extraction (0 = one below 20k vertices, else up to 8)")
      ->envname("TOPOMATCH_EXTRACT_THREADS")
      ->capture_default_str();
  cmd->add_option("--max-header-bytes", config.max_header_bytes, "request line plus headers")
      ->envname("TOPOMATCH_MAX_HEADER_BYTES")
      ->capture_default_str();
  cmd->add_option("--max-header-count", config.max_header_count, "header fields per request")
      ->envname("TOPOMATCH_MAX_HEADER_COUNT")
      ->capture_default_str();
  add_milliseconds(*cmd, "--read-timeout-ms", config.read_timeout, "time to receive a whole request; then 408",
                   "TOPOMATCH_READ_TIMEOUT_MS");
  add_milliseconds(*cmd, "--idle-timeout-ms", config.idle_timeout, "keep-alive wait for the next request",
                   "TOPOMATCH_IDLE_TIMEOUT_MS");
  add_milliseconds(*cmd, "--write-timeout-ms", config.write_timeout, "time to send one response",
                   "TOPOMATCH_WRITE_TIMEOUT_MS");
  add_milliseconds(*cmd, "--shutdown-timeout-ms", config.shutdown_timeout,
                   "after SIGINT/SIGTERM, wait for requests in flight", "TOPOMATCH_SHUTDOWN_TIMEOUT_MS");
  add_prefilter_options(*cmd, args->prefilter);
  add_milliseconds(*cmd, "--follow-ms", args->follow,
                   "apply other processes' ingests and deletes to this server's index this often (0 = never)",
                   "TOPOMATCH_FOLLOW_MS", 0);
  cmd->callback([args] { exit_code() = run_serve(*args); });
}

}  // namespace

int run_command_line(int argc, char** argv) {
  CLI::App app{"topomatch: find the same 3D object in another pose"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "topomatch 0.1.0");
  for (auto* add : {add_check, add_generate, add_describe, add_search, add_eval, add_ingest, add_models, add_remove,
                    add_reindex, add_serve})
    add(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "topomatch: internal error: " << e.what() << "\n";
    return 2;
  }
  return exit_code();
}

}  // namespace topomatch::cli
