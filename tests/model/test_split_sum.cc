// Split-independent sums (core/split_sum.h): the same bits in any order of the terms and for any
// split of them between two ranks; within rounding of the exact sum; NaN only where a term is.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "core/split_sum.h"

using mfgp::Collective;
using mfgp::SplitSum;

namespace {

// One side of a two-rank job, played in one process: rank 1 runs first and leaves its buffer here;
// rank 0 then adds it in its reduction. MaxAll returns the bounds both ranks would agree on (the
// test knows them).
class TwoRanks : public Collective {
 public:
  TwoRanks(int rank, std::vector<double>* partial, std::vector<double> bounds)
      : rank_(rank), partial_(partial), bounds_(std::move(bounds)) {}
  int rank() const override { return rank_; }
  int ranks() const override { return 2; }
  void SumAll(double* values, std::size_t n) override { SumToRoot(values, n); }
  void SumToRoot(double* values, std::size_t n) override {
    if (rank_ == 1) {
      partial_->assign(values, values + n);
    } else {
      for (std::size_t i = 0; i < n; ++i) values[i] += (*partial_)[i];
    }
  }
  void MaxAll(double* values, std::size_t n) override {
    for (std::size_t i = 0; i < n; ++i) values[i] = std::max(values[i], bounds_[i]);
  }
  void Broadcast(double*, std::size_t) override {}
  std::vector<std::string> GatherToRoot(const std::string&) override { return {}; }
  double bytes() const override { return 0; }

 private:
  int rank_;
  std::vector<double>* partial_;
  std::vector<double> bounds_;
};

// 60 terms of 5 values in segments {2, 3}: magnitudes from 1e-9 to 1e9, both signs, so that plain
// double sums depend on the order.
std::vector<std::vector<double>> Terms() {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0), e(-9.0, 9.0);
  std::vector<std::vector<double>> terms(60, std::vector<double>(5));
  for (auto& t : terms)
    for (double& x : t) x = u(rng) * std::pow(10.0, e(rng));
  return terms;
}

// Term indices 0..59, in order.
std::vector<int> InOrder() {
  std::vector<int> all(60);
  std::iota(all.begin(), all.end(), 0);
  return all;
}

std::vector<double> SumOf(const std::vector<std::vector<double>>& terms, const std::vector<int>& order,
                          Collective* collective = nullptr) {
  SplitSum sum;
  sum.Reset({2, 3}, 60);
  for (int i : order) {
    double* t = sum.NewTerm();
    std::copy(terms[static_cast<std::size_t>(i)].begin(), terms[static_cast<std::size_t>(i)].end(), t);
  }
  std::vector<double> out(5);
  sum.Finish(collective, false, out.data());
  return out;
}

std::vector<double> SegmentBounds(const std::vector<std::vector<double>>& terms) {
  std::vector<double> b(2, 0.0);
  for (const auto& t : terms) {
    for (int i = 0; i < 5; ++i) b[i < 2 ? 0 : 1] = std::max(b[i < 2 ? 0 : 1], std::abs(t[static_cast<std::size_t>(i)]));
  }
  return b;
}

}  // namespace

TEST_CASE("split sums: the same bits in every order, where plain double sums differ", "[split_sum]") {
  const auto terms = Terms();
  std::vector<int> order = InOrder();
  const std::vector<double> first = SumOf(terms, order);
  std::mt19937 rng(11);
  int plain_differs = 0;
  for (int trial = 0; trial < 20; ++trial) {
    std::shuffle(order.begin(), order.end(), rng);
    const std::vector<double> again = SumOf(terms, order);
    for (int i = 0; i < 5; ++i) REQUIRE(again[static_cast<std::size_t>(i)] == first[static_cast<std::size_t>(i)]);
    double plain = 0.0, in_order = 0.0;
    for (int k : order) plain += terms[static_cast<std::size_t>(k)][4];
    for (int k = 0; k < 60; ++k) in_order += terms[static_cast<std::size_t>(k)][4];
    plain_differs += plain != in_order ? 1 : 0;
  }
  CHECK(plain_differs > 0);  // the data exercise rounding: a plain sum would fail the check above
}

TEST_CASE("split sums: two ranks' shares give the one-process bits for every split", "[split_sum]") {
  const auto terms = Terms();
  const std::vector<int> all = InOrder();
  const std::vector<double> one = SumOf(terms, all);
  const std::vector<double> bounds = SegmentBounds(terms);
  for (int split : {1, 7, 30, 59}) {
    std::vector<double> partial;
    TwoRanks rank1(1, &partial, bounds), rank0(0, &partial, bounds);
    SumOf(terms, std::vector<int>(all.begin() + split, all.end()), &rank1);
    const std::vector<double> two = SumOf(terms, std::vector<int>(all.begin(), all.begin() + split), &rank0);
    for (int i = 0; i < 5; ++i) REQUIRE(two[static_cast<std::size_t>(i)] == one[static_cast<std::size_t>(i)]);
  }
}

TEST_CASE("split sums: within rounding of the exact sum", "[split_sum]") {
  const auto terms = Terms();
  const std::vector<int> all = InOrder();
  const std::vector<double> got = SumOf(terms, all);
  const std::vector<double> bounds = SegmentBounds(terms);
  for (int i = 0; i < 5; ++i) {
    __float128 exact = 0;  // 113-bit significand: exact for these 60 terms to far below a double's ulp
    for (const auto& t : terms) exact += static_cast<__float128>(t[static_cast<std::size_t>(i)]);
    const double reference = static_cast<double>(exact);
    const double bound = bounds[i < 2 ? 0 : 1];
    // One rounding of the result, plus the dropped parts (below 60^2 2^-104 of 60 B).
    CHECK(std::abs(got[static_cast<std::size_t>(i)] - reference) <=
          std::abs(reference) * 1.2e-16 + 60.0 * bound * 1e-25);
  }
}

TEST_CASE("split sums: streaming with the measured bound equals the stored sum", "[split_sum]") {
  const auto terms = Terms();
  SplitSum sum;
  sum.Reset({2, 3}, 60);
  sum.SetBounds(SegmentBounds(terms), nullptr);
  for (const auto& t : terms) sum.Add(t.data());
  std::vector<double> streamed(5);
  sum.Finish(nullptr, true, streamed.data());
  const std::vector<int> all = InOrder();
  const std::vector<double> stored = SumOf(terms, all);
  for (int i = 0; i < 5; ++i) CHECK(streamed[static_cast<std::size_t>(i)] == stored[static_cast<std::size_t>(i)]);
}

TEST_CASE("split sums: a non-finite term makes its segment NaN and the other stays, raw values pass", "[split_sum]") {
  auto terms = Terms();
  terms[17][3] = std::numeric_limits<double>::infinity();
  const std::vector<int> all = InOrder();
  const std::vector<double> got = SumOf(terms, all);
  CHECK(std::isfinite(got[0]));
  CHECK(std::isfinite(got[1]));
  for (int i = 2; i < 5; ++i) CHECK(std::isnan(got[static_cast<std::size_t>(i)]));
  SplitSum sum;
  sum.Reset({1}, 2);
  sum.NewTerm()[0] = 0.0;
  double out = 1.0, raw[2] = {0.25, -3.0};
  sum.Finish(nullptr, false, &out, raw, 2);
  CHECK(out == 0.0);
  CHECK(raw[0] == 0.25);
  CHECK(raw[1] == -3.0);
}
