// The endpoints of docs/api.md over Store (metadata, uploads) and Snapshot
// (ranking, paper section 4), with analyze() (section 3) for uploads.
#include "topomatch/api/service.hpp"

#include "topomatch/api/auth.hpp"
#include "topomatch/api/encoded_display_mesh.hpp"
#include "topomatch/api/http_error.hpp"
#include "topomatch/api/media_type.hpp"
#include "topomatch/api/multipart.hpp"
#include "topomatch/api/query_string.hpp"
#include "service_json.hpp"
#include "topomatch/base/cpu_budget.hpp"
#include "topomatch/base/ms_since.hpp"
#include "topomatch/base/sha256.hpp"
#include "topomatch/match/spectral_similarity.hpp"
#include "topomatch/mesh/display_mesh.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <exception>
#include <filesystem>
#include <initializer_list>

namespace topomatch::api {

namespace {
using json = nlohmann::json;
Response json_response(unsigned status, const json& body) {
  Response response;
  response.status = status;
  // Names and labels come from clients: never let invalid UTF-8 throw here.
  response.body = body.dump(-1, ' ', false, json::error_handler_t::replace);
  return response;
}

/// Refuses parameters the route does not know, so that a typo ("kk=5") is an
/// error that names it rather than a silently ignored setting, and a parameter
/// given twice ("k=2&k=3"), which two readers of the URL (a cache, a proxy's
/// rule, this server) could take differently.
Expected<void> only_params(const Target& target, std::initializer_list<std::string_view> known) {
  for (std::size_t i = 0; i < target.query.size(); ++i) {
    const std::string& name = target.query[i].first;
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      return make_error(ErrorCode::bad_parameter, "unknown parameter '" + name + "'");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (target.query[j].first == name) {
        return make_error(ErrorCode::bad_parameter, "parameter '" + name + "' is given more than once");
      }
    }
  }
  return {};
}

Expected<storage::ModelId> model_id(const RouteMatch& match) {
  const std::string& text = match.id.value_or("");
  storage::ModelId id = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), id);
  if (ec != std::errc{} || end != text.data() + text.size() || text.empty() || text.front() == '+' || id <= 0) {
    return make_error(ErrorCode::bad_parameter, "parameter 'id' must be a positive integer, got '" + text + "'");
  }
  return id;
}

struct Upload {
  std::string_view bytes;
  std::optional<MeshFormat> format;  ///< nullopt: let the reader sniff
  std::string filename;              ///< from a multipart part, else empty
};

/// The mesh bytes of a raw or multipart/form-data body and the format hint:
/// ?format= first, then the (part's) Content-Type, then the file name's
/// extension; none of them: sniffed by the reader.
Expected<Upload> upload_of(const Request& request, const Target& target) {
  Upload upload;
  std::string content_type(request.header("Content-Type").value_or(""));
  if (auto media = parsed_media_type(content_type); media && media->type == "multipart/form-data") {
    auto boundary = multipart_boundary(content_type);
    if (!boundary) return make_error(ErrorCode::bad_parameter, "multipart/form-data without a valid boundary");
    auto parts = multipart_parts(request.body, *boundary);
    if (!parts) return std::unexpected(parts.error());
    const MultipartPart* chosen = nullptr;
    for (std::string_view field : {"mesh", "file"}) {
      for (const auto& part : *parts) {
        if (!chosen && part.name == field) chosen = &part;
      }
    }
    for (const auto& part : *parts) {
      if (!chosen && !part.filename.empty()) chosen = &part;
    }
    if (!chosen) {
      return make_error(ErrorCode::bad_parameter, "multipart body has no file field (send it as -F mesh=@file)");
    }
    upload.bytes = chosen->body;
    upload.filename = chosen->filename;
    content_type = chosen->content_type;
  } else {
    upload.bytes = request.body;
  }

  if (auto name = target.param("format")) {
    upload.format = mesh_format_from_name(*name);
    if (!upload.format) {
      return make_error(ErrorCode::bad_parameter, "parameter 'format' must be off, obj, ply or stl");
    }
    return upload;
  }
  upload.format = mesh_format_from_content_type(content_type);
  if (!upload.format && !upload.filename.empty()) {
    upload.format = mesh_format_from_name(std::filesystem::path(upload.filename).extension().string());
  }
  return upload;
}

/// The most candidates a search may ask the prefilter for: beyond this an
/// exact search (exact=1) is as fast.
constexpr std::size_t max_candidates = 10000;

struct SearchParams {
  index::SearchOptions search;
  bool explain = false;
};

Expected<SearchParams> search_params(const Target& target, const ServiceOptions& options) {
  SearchParams params;
  auto k = int_param(target, "k", static_cast<std::int64_t>(options.default_k), 1,
                     static_cast<std::int64_t>(options.max_k));
  if (!k) return std::unexpected(k.error());
  auto wt = double_param(target, "wt", MatchOptions{}.wt, 0.0, 1.0);
  if (!wt) return std::unexpected(wt.error());
  auto ws = double_param(target, "ws", MatchOptions{}.ws, 0.0, 1.0);
  if (!ws) return std::unexpected(ws.error());
  auto explain = bool_param(target, "explain", false);
  if (!explain) return std::unexpected(explain.error());
  auto exact = bool_param(target, "exact", false);
  if (!exact) return std::unexpected(exact.error());
  auto candidates = int_param(target, "candidates", 0, 10, static_cast<std::int64_t>(max_candidates));
  if (!candidates) return std::unexpected(candidates.error());
  auto expand = bool_param(target, "expand", true);
  if (!expand) return std::unexpected(expand.error());
  auto diffuse = bool_param(target, "diffuse", true);
  if (!diffuse) return std::unexpected(diffuse.error());
  params.search.rank.expand = *expand;
  params.search.diffuse = *diffuse;
  params.search.exact = *exact;
  params.search.candidates = static_cast<std::size_t>(*candidates);
  if (auto method = target.param("method")) {
    auto parsed = method_from_name(*method);
    if (!parsed)
      return make_error(ErrorCode::bad_parameter, "parameter 'method' must be spectral, paper, shapedna or d2");
    params.search.method = *parsed;
  }
  params.search.rank.k = static_cast<std::size_t>(*k);
  params.search.rank.match = MatchOptions{*wt, *ws};
  params.search.rank.threads = options.rank_threads;
  params.explain = *explain;
  const Method method = params.search.method;
  if (*expand && target.param("expand") && method != Method::spectral)
    return make_error(ErrorCode::bad_parameter, "parameter 'expand' needs method spectral (" +
                                                    std::string(to_string(method)) + " has no query expansion)");
  if (*diffuse && target.param("diffuse") && method != Method::spectral)
    return make_error(ErrorCode::bad_parameter, "parameter 'diffuse' needs method spectral (" +
                                                    std::string(to_string(method)) + " ranks by the query alone)");
  if (params.explain && method != Method::spectral && method != Method::paper) {
    return make_error(ErrorCode::bad_parameter,
                      "parameter 'explain' needs method spectral or paper (" + std::string(to_string(method)) +
                          " has no point pairs)");
  }
  return params;
}

/// max_vertices of a display mesh: 4 up to the reader's vertex limit.
Expected<std::size_t> display_vertices(const Target& target, const ServiceOptions& options) {
  auto n = int_param(target, "max_vertices", static_cast<std::int64_t>(options.default_display_vertices), 4,
                     static_cast<std::int64_t>(options.analyze.read.max_vertices));
  if (!n) return std::unexpected(n.error());
  return static_cast<std::size_t>(*n);
}

Response display_mesh_response(const DisplayMesh& mesh) {
  Response response;
  response.content_type = std::string(display_mesh_media_type);
  response.body = encoded_display_mesh(mesh);
  return response;
}

}  // namespace

RequestClass classify(std::string_view method, std::string_view target) {
  auto parsed = parse_target(target);
  if (!parsed) return {};
  if (!parsed->path.starts_with("/api/")) return {"static", false, false};
  auto match = match_route(method, parsed->path);
  if (!match) return {};
  const bool admin = match->route->id == RouteId::admin_ingest || match->route->id == RouteId::admin_remove;
  return {match->route->name, match->route->heavy, match->route->extracts, admin};
}

Service::Service(index::Index& index, ServiceOptions options)
    : index_(index), options_(std::move(options)), display_cache_(options_.display_cache_bytes) {
  options_.analyze.read.max_bytes = std::min(options_.analyze.read.max_bytes, options_.max_body_bytes);
  if (options_.admin_token && options_.admin_token->empty()) options_.admin_token.reset();
}

Response Service::handle_request(const Request& request) {
  Response response;
  try {
    response = dispatch(request);
  } catch (const std::exception& e) {
    response = error_response(Error{ErrorCode::internal_error, std::string("unexpected exception: ") + e.what()});
  } catch (...) {
    response = error_response(Error{ErrorCode::internal_error, "unexpected exception"});
  }
  // Every answer, JSON and errors too, as the page's files: a browser must
  // not guess a type other than the one sent.
  if (!response.header("X-Content-Type-Options")) response.headers.push_back({"X-Content-Type-Options", "nosniff"});
  return response;
}

namespace {

/// The handlers proper: each returns the response or the Error that becomes one.
class Handlers {
public:
  Handlers(index::Index& index, const ServiceOptions& options, Metrics& metrics, DisplayMeshCache& display_cache,
           const std::function<std::uint64_t()>& queue_depth)
      : index_(index), options_(options), metrics_(metrics), display_cache_(display_cache), queue_depth_(queue_depth) {}

  Expected<Response> run(RouteId id, const Request& request, const Target& target, const RouteMatch& match) {
    switch (id) {
      case RouteId::search: return search(request, target);
      case RouteId::similar: return similar(target, match);
      case RouteId::describe: return describe(request, target);
      case RouteId::mesh: return mesh(request, target);
      case RouteId::list_models: return list_models(target);
      case RouteId::labels: return labels(target);
      case RouteId::get_model: return get_model(target, match);
      case RouteId::model_mesh: return model_mesh(request, target, match);
      case RouteId::admin_ingest: return admin_ingest(request, target);
      case RouteId::admin_remove: return admin_remove(request, target, match);
      case RouteId::healthz: return healthz(target);
      case RouteId::metrics: return metrics(target);
    }
    return make_error(ErrorCode::internal_error, "route without a handler");
  }

private:
  /// The CPU-time budget of a query's work, which also stops it once its
  /// client has gone (Request::cancelled); nullopt when there is neither.
  std::optional<CpuBudget> query_budget(const Request& request) const {
    if (options_.query_cpu_budget.count() <= 0 && !request.cancelled) return std::nullopt;
    std::optional<CpuBudget> budget(std::in_place, options_.query_cpu_budget);
    budget->cancel_on(request.cancelled.get());
    return budget;
  }

  /// The extraction of an upload. A query (search, describe: stored nowhere,
  /// open to anyone) is held to the query limits and the CPU-time budget, and
  /// stops when its client goes.
  Expected<Analysis> analyzed(const Upload& upload, AnalyzeOptions options, bool query, const Request& request) {
    Execution execution = options_.extraction;
    std::optional<CpuBudget> budget;
    if (query) {
      options.read = query_read_options(options.read);
      budget = query_budget(request);
      if (budget) execution.budget = &*budget;
    }
    auto start = Clock::now();
    auto analysis = analyze(std::as_bytes(std::span(upload.bytes.data(), upload.bytes.size())), upload.format, options,
                            execution);
    metrics_.record_extraction(ms_since(start) / 1000.0);
    if (!analysis && query && analysis.error().code == ErrorCode::mesh_too_large) {
      Error error = analysis.error();
      error.message += query_limits_note();
      return std::unexpected(std::move(error));
    }
    return analysis;
  }

  /// What a query is read with: the query limits, and simplified above
  /// query_simplify_vertices.
  ReadOptions query_read_options(ReadOptions read) const {
    read.max_vertices = std::min(read.max_vertices, options_.max_query_vertices);
    read.max_faces = std::min(read.max_faces, options_.max_query_faces);
    read.simplify_above = options_.query_simplify_vertices;
    return read;
  }

  std::string query_limits_note() const {
    return " (the limit for meshes sent to search, describe or mesh: max_query_vertices " +
           std::to_string(options_.max_query_vertices) + ", max_query_faces " + std::to_string(options_.max_query_faces) +
           "; larger than query_simplify_vertices " + std::to_string(options_.query_simplify_vertices) +
           " is simplified to it)";
  }

  /// Results as JSON. Spectral: each result's points score (its points
  /// matched to the query's) and, with `explain`, the pairs; paper: the
  /// pairs with `explain`. Positions come from the query's and the stored
  /// model's descriptors.
  Expected<json> results_json(const std::vector<index::SnapshotHit>& hits, const index::QueryDescriptors& query,
                              const Descriptor* query_descriptor, const SearchParams& params) {
    const Method method = params.search.method;
    json results = json::array();
    const bool points = method == Method::spectral || (method == Method::paper && params.explain);
    auto data = points ? index_.snapshot() : nullptr;
    for (const auto& hit : hits) {
      json entry = hit_json(hit, method);
      if (points) {
        auto ref = data->find(hit.id);
        if (!ref) continue;  // removed since the ranking; its pairs are gone with it
        std::vector<PointMatch> pairs;
        if (method == Method::spectral) {
          const SpectralSignature* stored = ref->spectral();
          if (!stored || !query.spectral) continue;
          PointsMatch m = spectral_points_match(*query.spectral, *stored);
          entry["terms"]["points"] = m.score;
          pairs = std::move(m.pairs);
        } else {
          pairs = model_similarity(*query.paper, ref->signature(), params.search.rank.match, true).pairs;
        }
        if (params.explain) {
          auto stored = index_.descriptor(hit.id);
          if (!stored) {
            if (stored.error().code == ErrorCode::not_found) continue;
            return std::unexpected(stored.error());
          }
          entry["pairs"] = pairs_json(pairs, query_descriptor, *stored);
        }
      }
      results.push_back(std::move(entry));
    }
    return results;
  }

  /// What a search and a stored model's similar answer alike: the query,
  /// the method, how it was ranked and the results.
  json ranking_body(json query, const SearchParams& params, json results) const {
    json body{{"query", std::move(query)},
              {"method", std::string(to_string(params.search.method))},
              {"prefiltered", index_.prefiltered(params.search)},
              {"results", std::move(results)}};
    if (params.search.method == Method::spectral) {
      body["expand"] = params.search.rank.expand;
      body["diffused"] = index_.diffused(params.search);
    }
    return body;
  }

  Expected<Response> search(const Request& request, const Target& target) {
    auto start = Clock::now();
    if (auto ok = only_params(target, {"k", "wt", "ws", "method", "explain", "exact", "candidates", "expand", "diffuse", "format"}); !ok) {
      return std::unexpected(ok.error());
    }
    auto params = search_params(target, options_);
    if (!params) return std::unexpected(params.error());
    auto upload = upload_of(request, target);
    if (!upload) return std::unexpected(upload.error());
    auto analysis = analyzed(*upload, analyze_options_for(params->search.method, options_.analyze), true, request);
    if (!analysis) return std::unexpected(analysis.error());
    const index::QueryDescriptors query = index::query_descriptors(*analysis);
    auto hits = index_.search(query, params->search);
    if (!hits) return std::unexpected(hits.error());
    auto results = results_json(*hits, query, &analysis->topo, *params);
    if (!results) return std::unexpected(results.error());
    json body = ranking_body(query_summary_json(*analysis), *params, std::move(*results));
    body["query"]["points"] = points_json(analysis->topo, analysis->spectral ? &*analysis->spectral : nullptr);
    body["took_ms"] = ms_since(start);
    return json_response(200, body);
  }

  Expected<Response> similar(const Target& target, const RouteMatch& match) {
    auto start = Clock::now();
    if (auto ok = only_params(target, {"k", "wt", "ws", "method", "explain", "exact", "candidates", "expand", "diffuse"}); !ok) return std::unexpected(ok.error());
    auto id = model_id(match);
    if (!id) return std::unexpected(id.error());
    auto params = search_params(target, options_);
    if (!params) return std::unexpected(params.error());
    auto data = index_.snapshot();
    auto ref = data->find(*id);
    if (!ref) {
      // Stored but not rankable (its ranking row did not decode when the
      // index loaded, or another process added it since the last follow):
      // GET /models/{id} shows it, so it is not a 404.
      auto record = index_.get(*id);
      if (record) {
        return make_error(ErrorCode::conflict,
                          "model " + std::to_string(*id) +
                              " is stored but not in the ranking index: its stored ranking data did not decode "
                              "(see the server's start-up log; run `topomatch reindex` and restart the server), "
                              "or another process has just added it");
      }
      if (record.error().code != ErrorCode::not_found) return std::unexpected(record.error());
      return make_error(ErrorCode::not_found, "no model with id " + std::to_string(*id));
    }
    auto hits = index_.search_similar(*id, params->search);
    if (!hits) return std::unexpected(hits.error());
    index::QueryDescriptors query;
    query.paper = ref->signature();
    if (const auto* s = ref->spectral()) query.spectral = *s;
    std::optional<Descriptor> query_descriptor;
    if (params->explain) {
      auto stored = index_.descriptor(*id);
      if (!stored) return std::unexpected(stored.error());
      query_descriptor = std::move(*stored);
    }
    auto results = results_json(*hits, query, query_descriptor ? &*query_descriptor : nullptr, *params);
    if (!results) return std::unexpected(results.error());
    json query_json{{"id", *id}, {"name", ref->name()}};
    query_json["label"] = ref->label() ? json(*ref->label()) : json(nullptr);
    json body = ranking_body(std::move(query_json), *params, std::move(*results));
    body["took_ms"] = ms_since(start);
    return json_response(200, body);
  }

  Expected<Response> describe(const Request& request, const Target& target) {
    auto start = Clock::now();
    if (auto ok = only_params(target, {"format"}); !ok) return std::unexpected(ok.error());
    auto upload = upload_of(request, target);
    if (!upload) return std::unexpected(upload.error());
    // ShapeDNA solves on the whole mesh: a baseline only ingest pays for.
    AnalyzeOptions options = options_.analyze;
    options.with_shapedna = false;
    auto analysis = analyzed(*upload, options, true, request);
    if (!analysis) return std::unexpected(analysis.error());
    json body = analysis_json(*analysis);
    body["took_ms"] = ms_since(start);
    return json_response(200, body);
  }

  Expected<Response> mesh(const Request& request, const Target& target) {
    if (auto ok = only_params(target, {"max_vertices", "format"}); !ok) return std::unexpected(ok.error());
    auto max_vertices = display_vertices(target, options_);
    if (!max_vertices) return std::unexpected(max_vertices.error());
    auto upload = upload_of(request, target);
    if (!upload) return std::unexpected(upload.error());
    // Open to anyone and sent the same file as a search: the query limits,
    // and the query's CPU-time budget.
    ReadOptions read = query_read_options(options_.analyze.read);
    auto budget = query_budget(request);
    if (budget) read.budget = &*budget;
    auto shown = display_mesh(std::as_bytes(std::span(upload->bytes.data(), upload->bytes.size())), upload->format,
                              read, *max_vertices);
    if (!shown) {
      Error error = shown.error();
      if (error.code == ErrorCode::mesh_too_large) error.message += query_limits_note();
      return std::unexpected(std::move(error));
    }
    Response response = display_mesh_response(*shown);
    response.headers.push_back({"Cache-Control", "no-store"});
    return response;
  }

  /// The stored bytes never change under an id, so the ETag is their hash
  /// and the size asked for, and it keys the cache too; no-cache rather than
  /// a max-age, because a rebuilt database hands the same ids to other models.
  Expected<Response> model_mesh(const Request& request, const Target& target, const RouteMatch& match) {
    if (auto ok = only_params(target, {"max_vertices"}); !ok) return std::unexpected(ok.error());
    auto id = model_id(match);
    if (!id) return std::unexpected(id.error());
    auto max_vertices = display_vertices(target, options_);
    if (!max_vertices) return std::unexpected(max_vertices.error());
    auto record = index_.get(*id);
    if (!record) return std::unexpected(record.error());
    const std::string etag = "\"" + record->sha256.substr(0, 32) + "-" + std::to_string(*max_vertices) + "-" +
                             std::string(display_mesh_magic) + "\"";
    std::vector<Header> headers{{"ETag", etag}, {"Cache-Control", "no-cache"}};
    if (auto tags = request.header("If-None-Match"); tags && etag_matches(*tags, etag)) {
      Response response;
      response.status = 304;
      response.content_type.clear();
      response.headers = std::move(headers);
      return response;
    }
    if (auto cached = display_cache_.get(etag)) {
      metrics_.record_display_mesh(true);
      Response response;
      response.content_type = std::string(display_mesh_media_type);
      response.body = *cached;
      response.headers = std::move(headers);
      return response;
    }
    auto bytes = index_.mesh_bytes(*id);
    if (!bytes) return std::unexpected(bytes.error());
    if (!*bytes) {
      return make_error(ErrorCode::not_found,
                        "model " + std::to_string(*id) + " has no stored mesh (it was ingested without its bytes)");
    }
    auto shown = display_mesh(std::as_bytes(std::span((*bytes)->data(), (*bytes)->size())), record->format,
                              options_.analyze.read, *max_vertices);
    if (!shown) return std::unexpected(shown.error());
    Response response = display_mesh_response(*shown);
    display_cache_.put(etag, std::make_shared<const std::string>(response.body));
    metrics_.record_display_mesh(false);
    response.headers = std::move(headers);
    return response;
  }

  Expected<Response> labels(const Target& target) {
    if (auto ok = only_params(target, {}); !ok) return std::unexpected(ok.error());
    auto labels = index_.labels();
    if (!labels) return std::unexpected(labels.error());
    json rows = json::array();
    for (const auto& row : *labels) {
      rows.push_back(json{{"label", row.label ? json(*row.label) : json(nullptr)}, {"models", row.models}});
    }
    return json_response(200, json{{"labels", std::move(rows)}});
  }

  Expected<Response> list_models(const Target& target) {
    if (auto ok = only_params(target, {"offset", "limit", "label", "after", "name"}); !ok) return std::unexpected(ok.error());
    storage::ModelQuery query;
    auto offset = int_param(target, "offset", 0, 0, std::numeric_limits<std::int64_t>::max());
    if (!offset) return std::unexpected(offset.error());
    auto after = int_param(target, "after", 0, 0, std::numeric_limits<std::int64_t>::max());
    if (!after) return std::unexpected(after.error());
    query.after = *after;
    auto limit = int_param(target, "limit", static_cast<std::int64_t>(query.limit), 1,
                           static_cast<std::int64_t>(storage::ModelQuery::max_page_size));
    if (!limit) return std::unexpected(limit.error());
    query.offset = static_cast<std::uint64_t>(*offset);
    query.limit = static_cast<std::uint64_t>(*limit);
    if (auto label = target.param("label")) query.label = std::string(*label);
    if (auto name = target.param("name"); name && !name->empty()) query.name = std::string(*name);
    auto page = index_.list(query);
    if (!page) return std::unexpected(page.error());
    json models = json::array();
    for (const auto& summary : page->models) models.push_back(summary_json(summary));
    json body{{"models", std::move(models)}, {"total", page->total}, {"offset", query.offset}, {"limit", query.limit}};
    if (query.after) body["after"] = query.after;
    // The cursor of the next page, when there may be one: pass it as `after`.
    body["next_after"] = page->models.size() == query.limit ? json(page->models.back().id) : json(nullptr);
    return json_response(200, body);
  }

  Expected<Response> get_model(const Target& target, const RouteMatch& match) {
    if (auto ok = only_params(target, {}); !ok) return std::unexpected(ok.error());
    auto id = model_id(match);
    if (!id) return std::unexpected(id.error());
    auto record = index_.get(*id);
    if (!record) return std::unexpected(record.error());
    auto descriptor = index_.descriptor(*id);
    if (!descriptor) return std::unexpected(descriptor.error());
    auto spectral = index_.spectral(*id);
    if (!spectral && spectral.error().code != ErrorCode::not_found) return std::unexpected(spectral.error());
    return json_response(200, model_json(*record, *descriptor, spectral ? &*spectral : nullptr));
  }

  Expected<Response> admin_ingest(const Request& request, const Target& target) {
    if (auto ok = admin_authorized(request.header("Authorization"), options_.admin_token); !ok) {
      return std::unexpected(ok.error());
    }
    if (auto ok = only_params(target, {"name", "label", "format"}); !ok) return std::unexpected(ok.error());
    for (const char* param : {"name", "label"})
      if (auto given = target.param(param); given && !valid_utf8(*given))
        return make_error(ErrorCode::bad_parameter, "parameter '" + std::string(param) + "' is not valid UTF-8");
    auto upload = upload_of(request, target);
    if (!upload) return std::unexpected(upload.error());
    if (!valid_utf8(upload->filename))
      return make_error(ErrorCode::bad_parameter, "the uploaded file's name is not valid UTF-8: pass ?name=");
    std::string bytes(upload->bytes);
    auto bytes_span = std::as_bytes(std::span(bytes.data(), bytes.size()));

    // Identical bytes: answer the stored model without extracting again.
    if (auto existing = index_.find_by_sha256(sha256_hex(bytes_span)); !existing) {
      return std::unexpected(existing.error());
    } else if (*existing) {
      auto record = index_.get(**existing);
      if (!record) return std::unexpected(record.error());
      json body = summary_json(*record);
      body["existed"] = true;
      return json_response(200, body);
    }

    auto analysis = analyzed(*upload, options_.analyze, false, request);
    if (!analysis) return std::unexpected(analysis.error());
    std::string name;
    if (auto given = target.param("name"); given && !given->empty()) {
      name = std::string(*given);
    } else if (!upload->filename.empty()) {
      name = std::filesystem::path(upload->filename).filename().string();
    } else {
      name = "upload-" + sha256_hex(bytes_span).substr(0, 12);
    }
    std::optional<std::string> label;
    if (auto given = target.param("label"); given && !given->empty()) label = std::string(*given);
    json metadata{{"source", "http"}};
    if (!upload->filename.empty()) metadata["filename"] = upload->filename;
    auto model = storage::new_model(std::move(name), std::move(bytes), *analysis, std::move(label),
                                    metadata.dump(-1, ' ', false, json::error_handler_t::replace));
    auto stored = index_.put(model);
    if (!stored) return std::unexpected(stored.error());
    json body = summary_json(stored->record);
    body["existed"] = stored->existed;
    return json_response(stored->existed ? 200 : 201, body);
  }

  Expected<Response> admin_remove(const Request& request, const Target& target, const RouteMatch& match) {
    if (auto ok = admin_authorized(request.header("Authorization"), options_.admin_token); !ok) {
      return std::unexpected(ok.error());
    }
    if (auto ok = only_params(target, {}); !ok) return std::unexpected(ok.error());
    auto id = model_id(match);
    if (!id) return std::unexpected(id.error());
    if (auto removed = index_.remove(*id); !removed) return std::unexpected(removed.error());
    return json_response(200, json{{"id", *id}, {"removed", true}});
  }

  Expected<Response> healthz(const Target& target) {
    if (auto ok = only_params(target, {}); !ok) return std::unexpected(ok.error());
    auto count = index_.count();
    if (!count) return std::unexpected(count.error());
    return json_response(200, json{{"status", "ok"}, {"models", *count}});
  }

  Expected<Response> metrics(const Target& target) {
    if (auto ok = only_params(target, {}); !ok) return std::unexpected(ok.error());
    Response response;
    response.content_type = "text/plain; version=0.0.4; charset=utf-8";
    response.body = metrics_.prometheus_text(index_.size(), queue_depth_ ? queue_depth_() : 0);
    return response;
  }

  index::Index& index_;
  const ServiceOptions& options_;
  Metrics& metrics_;
  DisplayMeshCache& display_cache_;
  const std::function<std::uint64_t()>& queue_depth_;
};

}  // namespace

Response Service::dispatch(const Request& request) {
  if (request.body.size() > options_.max_body_bytes) {
    return error_response(Error{ErrorCode::body_too_large, "request body is over the limit of " +
                                                               std::to_string(options_.max_body_bytes) + " bytes"});
  }
  auto target = parse_target(request.target);
  if (!target) return error_response(target.error());
  if (!target->path.starts_with("/api/")) {
    if (const StaticAsset* asset = find_asset(options_.assets, target->path)) {
      // HEAD is answered as GET; the server sends its headers only.
      if (request.method == "GET" || request.method == "HEAD") return static_asset_response(*asset, request);
      Response response = error_response(
          Error{ErrorCode::method_not_allowed, echoed(request.method) + " is not allowed here; allowed: GET, HEAD"});
      response.headers.push_back({"Allow", "GET, HEAD"});
      return response;
    }
  }
  auto match = match_route(request.method, target->path);
  if (!match) {
    Response response = error_response(match.error());
    if (match.error().code == ErrorCode::method_not_allowed) {
      response.headers.push_back({"Allow", allowed_methods(target->path)});
    }
    return response;
  }
  Handlers handlers(index_, options_, metrics_, display_cache_, queue_depth_);
  auto response = handlers.run(match->route->id, request, *target, *match);
  if (!response) return error_response(response.error());
  return std::move(*response);
}

}  // namespace topomatch::api
