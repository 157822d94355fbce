// The start of a shared training (model/shared_training.h): a rank that holds no feature rows
// builds the model's structure (ModelFrame) and receives the root's initial values
// (ShareModelState). Played in one process: the root's broadcasts are recorded, then replayed to
// the other rank.
#include <catch2/catch.hpp>
#include <deque>
#include <string>
#include <vector>

#include "core/collective.h"
#include "core/error.h"
#include "model/init.h"
#include "model/params.h"
#include "model/shared_training.h"
#include "support/synthetic.h"

using namespace mfgp;
using namespace mfgp::model;
using mfgp::testing::PaperVariant;
using mfgp::testing::SyntheticData;

namespace {

// Rank 0 records what it broadcasts; rank 1 receives the recorded payloads in order.
class Replay : public Collective {
 public:
  Replay(int rank, std::deque<std::vector<double>>* wire) : rank_(rank), wire_(wire) {}
  int rank() const override { return rank_; }
  int ranks() const override { return 2; }
  void SumAll(double*, std::size_t) override {}
  void SumToRoot(double*, std::size_t) override {}
  void MaxAll(double*, std::size_t) override {}
  void Broadcast(double* values, std::size_t n) override {
    if (rank_ == 0) {
      wire_->emplace_back(values, values + n);
      return;
    }
    REQUIRE(!wire_->empty());
    REQUIRE(wire_->front().size() == n);
    std::copy(wire_->front().begin(), wire_->front().end(), values);
    wire_->pop_front();
  }
  std::vector<std::string> GatherToRoot(const std::string&) override { return {}; }
  double bytes() const override { return 0; }

 private:
  int rank_;
  std::deque<std::vector<double>>* wire_;
};

ModelConfig Sparse(const std::string& variant) {
  ModelConfig c = PaperVariant(variant);
  c.approximation.type = Approximation::kVfe;
  c.approximation.inducing = 12;
  return c;
}

// The data a rank other than the root holds: every clip's rows and labels, no feature rows.
TrainingData WithoutRows(TrainingData data) {
  data.y.resize(0, data.y.cols());
  return data;
}

}  // namespace

TEST_CASE("a rank without feature rows starts from the root's initial model, every value equal", "[train][shared]") {
  const TrainingData data = SyntheticData(10, 4);
  const std::vector<std::string> names(4, "f");
  for (const char* variant : mfgp::testing::kPaperVariants) {
    INFO(variant);
    const ModelConfig config = Sparse(variant);
    const Model initial = InitialModel(config, data, names, 7);
    std::deque<std::vector<double>> wire;
    Replay root(0, &wire), other(1, &wire);
    Model sent = initial;
    ShareModelState(&root, &sent);
    Model got = ModelFrame(config, WithoutRows(data), names);
    ShareModelState(&other, &got);
    CHECK(wire.empty());
    REQUIRE(got.factors.size() == initial.factors.size());
    for (std::size_t f = 0; f < initial.factors.size(); ++f) {
      CHECK(got.factors[f].values == initial.factors[f].values);
      CHECK(got.factors[f].index == initial.factors[f].index);
      CHECK(got.factors[f].latent == initial.factors[f].latent);  // every bit
    }
    REQUIRE(got.phases.size() == initial.phases.size());
    for (std::size_t c = 0; c < got.phases.size(); ++c) {
      CHECK(got.phases[c].theta0 == initial.phases[c].theta0);
      CHECK(got.phases[c].dtheta == initial.phases[c].dtheta);
    }
    CHECK(got.hyper.beta == initial.hyper.beta);
    CHECK(got.hyper.gamma == initial.hyper.gamma);
    CHECK(got.hyper.w == initial.hyper.w);
    REQUIRE(got.inducing.size() == initial.inducing.size());
    for (std::size_t f = 0; f < got.inducing.size(); ++f) CHECK(got.inducing[f] == initial.inducing[f]);
    CHECK(got.dynamics_inducing == initial.dynamics_inducing);
    CHECK(ParameterLayout(got).Pack(got) == ParameterLayout(initial).Pack(initial));
    // The root's model is what it was.
    CHECK(ParameterLayout(sent).Pack(sent) == ParameterLayout(initial).Pack(initial));
  }
}

TEST_CASE("a rank whose model has another structure than the root's is an internal error", "[train][shared]") {
  const TrainingData data = SyntheticData(10, 4);
  const std::vector<std::string> names(4, "f");
  Model sent = InitialModel(Sparse("bgpdm-style"), data, names, 7);
  std::deque<std::vector<double>> wire;
  Replay root(0, &wire), other(1, &wire);
  ShareModelState(&root, &sent);
  ModelConfig other_config = Sparse("bgpdm-style");
  other_config.factors[0].dim += 1;  // another subject dimension
  Model got = ModelFrame(other_config, WithoutRows(data), names);
  try {
    ShareModelState(&other, &got);
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::kInternal);
    CHECK_THAT(e.message(), Catch::Matchers::Contains("another structure"));
  }
}
