#include "topomatch/eval/evaluate.hpp"

#include "topomatch/eval/features.hpp"
#include "topomatch/eval/report.hpp"
#include "topomatch/shapes/write_generated_shape.hpp"

#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

using namespace topomatch;
using namespace topomatch::eval;

namespace {

// Two creature species in three poses each: the smallest collection where a
// class has other members to find and other classes to pass over.
struct Collection {
  testing::TempDir dir;
  std::vector<Features> features;
  std::vector<LabeledModel> models;
};

const Collection& collection() {
  static const Collection* c = [] {
    auto* made = new Collection;
    std::vector<ExtractJob> jobs;
    std::vector<std::string> labels;
    for (int species : {0, 3})
      for (int pose : {0, 1, 2}) {
        ShapeOptions o;
        o.limbs = 4;
        o.species = species;
        o.pose = pose;
        o.target_vertices = 1500;
        const auto file = made->dir / ("s" + std::to_string(species) + "p" + std::to_string(pose) + ".off");
        REQUIRE(write_generated_shape(o, file));
        jobs.push_back({file, Variant::original});
        labels.push_back("species" + std::to_string(species));
      }
    FeatureOptions options;
    options.analyze.with_d2 = false;
    for (auto& f : extract_all(jobs, options)) {
      REQUIRE(f);
      made->features.push_back(std::move(*f));
    }
    for (std::size_t i = 0; i < jobs.size(); ++i) made->models.push_back({i, Variant::original, labels[i], &made->features[i]});
    return made;
  }();
  return *c;
}

}  // namespace

TEST_CASE("evaluate spectral: calibrating measures every term and ranks with what it measured",
          "[eval][evaluate]") {
  const auto& c = collection();
  SpectralRanking ranking;
  ranking.calibrate = true;
  const MethodResult r = evaluate(Method::spectral, c.models, MatchOptions{}, ranking);
  REQUIRE(r.calibration);
  for (const char* term : spectral_term_names) {
    INFO(term);
    REQUIRE(r.calibration->medians.contains(term));
    CHECK(r.calibration->medians.at(term) > 0.0);
  }
  CHECK(r.calibration->pairs == 15);
  CHECK(r.calibration->tau > 0.0);
  REQUIRE(r.ranked_with);
  CHECK(r.ranked_with->spectrum == r.calibration->medians.at("spectrum"));
  CHECK(r.ranked_with->shapedna == r.calibration->medians.at("shapedna"));
  CHECK(r.ranked_with->hks == r.calibration->medians.at("hks"));
  CHECK(r.ranked_with->tau == r.calibration->tau);
  CHECK(r.weights == product_weights);
  // The species differ in limb lengths: the nearest neighbour is always one's own.
  CHECK(r.overall.nn == 1.0);
}

TEST_CASE("evaluate spectral: the given constants are kept unless told to calibrate", "[eval][evaluate]") {
  const auto& c = collection();
  SpectralRanking ranking;
  ranking.constants.spectrum = 0.5;
  const MethodResult r = evaluate(Method::spectral, c.models, MatchOptions{}, ranking);
  REQUIRE(r.ranked_with);
  CHECK(r.ranked_with->spectrum == 0.5);
  REQUIRE(r.calibration);
  CHECK(r.calibration->medians.at("spectrum") != 0.5);
}

TEST_CASE("evaluate spectral: term weights change the ranking and are reported", "[eval][evaluate]") {
  const auto& c = collection();
  const MethodResult product = evaluate(Method::spectral, c.models, MatchOptions{});
  SpectralRanking points_only;
  points_only.weights = {0.0, 0.0, 0.0, 1.0};
  const MethodResult points = evaluate(Method::spectral, c.models, MatchOptions{}, points_only);
  CHECK(points.weights == points_only.weights);
  // Different terms give different distances, so different similarities.
  CHECK(points.within_class_similarity != Approx(product.within_class_similarity));
}

TEST_CASE("evaluate spectral: query expansion is on by default, off on request, alike on both ranking paths",
          "[eval][evaluate]") {
  const auto& c = collection();
  CHECK(evaluate(Method::spectral, c.models, MatchOptions{}).expand);
  // Doubled weights give the product's spectral distances through the
  // ablation path (which ranks by its metric alone, without the shape gate).
  SpectralRanking spectral_only;
  spectral_only.shape = false;
  spectral_only.diffuse = false;  // ablations rank by their metric alone
  const MethodResult product = evaluate(Method::spectral, c.models, MatchOptions{}, spectral_only);
  CHECK_FALSE(product.shape);
  SpectralRanking doubled;
  doubled.weights = {2.0, 2.0, 2.0, 0.0, 0.0};
  const MethodResult ablation = evaluate(Method::spectral, c.models, MatchOptions{}, doubled);
  CHECK(ablation.within_class_similarity == Approx(product.within_class_similarity).epsilon(1e-12));
  CHECK(ablation.between_class_similarity == Approx(product.between_class_similarity).epsilon(1e-12));
  CHECK(ablation.overall.map == Approx(product.overall.map).epsilon(1e-12));

  SpectralRanking plain;
  plain.expand = false;
  plain.shape = false;
  plain.diffuse = false;
  const MethodResult alone = evaluate(Method::spectral, c.models, MatchOptions{}, plain);
  CHECK_FALSE(alone.expand);
  doubled.expand = false;
  const MethodResult alone_ablation = evaluate(Method::spectral, c.models, MatchOptions{}, doubled);
  CHECK(alone_ablation.within_class_similarity == Approx(alone.within_class_similarity).epsilon(1e-12));
  // Expanded, a model is also compared through its nearest neighbour: the
  // similarities move.
  CHECK(alone.within_class_similarity != Approx(product.within_class_similarity).epsilon(1e-9));
  EvalRun run;
  run.results.push_back(alone);
  CHECK(metrics_json(EvalSettings{}, run)["methods"]["spectral"]["ranked_with"]["expand"] == false);
}
