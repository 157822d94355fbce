#include "core/split_sum.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace mfgp {

void SplitSum::Reset(const std::vector<std::size_t>& segments, int terms) {
  if (terms < 1) throw Error(ErrorKind::kInternal, "SplitSum", "at least one term");
  segment_ = segments;
  size_ = 0;
  for (std::size_t s : segments) size_ += s;
  terms_ = terms;
  grid_.assign(segments.size(), Grid());
  streaming_ = false;
  hi_.assign(size_, 0.0);
  lo_.assign(size_, 0.0);
  used_ = 0;
}

void SplitSum::MakeGrids(const std::vector<double>& bounds) {
  int e_terms = 0;
  std::frexp(static_cast<double>(terms_), &e_terms);  // terms <= 2^e_terms
  for (std::size_t k = 0; k < segment_.size(); ++k) {
    Grid& g = grid_[k];
    const double b = std::max(bounds[k], 1e-280);  // all-zero terms: any grid is exact
    g.finite = std::isfinite(bounds[k]);
    if (!g.finite) continue;
    int e = 0;
    std::frexp(static_cast<double>(terms_) * b, &e);  // C B <= 2^e
    const int hi = e + 2;                             // every |x| <= 2^(hi-2), sums < 2^(hi+1)
    const int lo = std::max(hi - 53 + e_terms + 2, -1000);
    if (hi > 1000) {
      g.finite = false;
      continue;
    }
    g.sigma_hi = std::ldexp(1.5, hi);
    g.sigma_lo = std::ldexp(1.5, lo);
  }
}

void SplitSum::SetBounds(std::vector<double> bounds, Collective* collective) {
  if (bounds.size() != segment_.size()) throw Error(ErrorKind::kInternal, "SplitSum", "one bound per segment");
  for (double& b : bounds) b = std::isnan(b) ? std::numeric_limits<double>::infinity() : std::abs(b);
  if (collective != nullptr) collective->MaxAll(bounds.data(), bounds.size());
  MakeGrids(bounds);
  streaming_ = true;
}

void SplitSum::PreRound(const double* term) {
  std::size_t i = 0;
  for (std::size_t k = 0; k < segment_.size(); ++k) {
    const Grid& g = grid_[k];
    const Eigen::Index n = static_cast<Eigen::Index>(segment_[k]);
    if (g.finite && n > 0) {
      const double s = g.sigma_hi, s2 = g.sigma_lo;
      // h = (s + x) - s is x on the grid 2^(E-52), exactly; x - h is exact, and on the grid
      // 2^(E2-52) it is (s2 + (x - h)) - s2. Additions round the same in SIMD lanes as in scalar
      // code, so Eigen's vectorised loop gives the scalar bits.
      const Eigen::Map<const Eigen::ArrayXd> x(term + i, n);
      Eigen::Map<Eigen::ArrayXd>(hi_.data() + i, n) += (s + x) - s;
      Eigen::Map<Eigen::ArrayXd>(lo_.data() + i, n) += (s2 + (x - ((s + x) - s))) - s2;
    }
    i += segment_[k];
  }
}

void SplitSum::Add(const double* term) {
  if (!streaming_) throw Error(ErrorKind::kInternal, "SplitSum", "Add before SetBounds");
  PreRound(term);
}

double* SplitSum::NewTerm() {
  if (used_ == stored_.size()) stored_.emplace_back();
  std::vector<double>& t = stored_[used_++];
  t.assign(size_, 0.0);
  return t.data();
}

void SplitSum::Finish(Collective* collective, bool all, double* out, double* raw, std::size_t n_raw) {
  if (!streaming_) {
    std::vector<double> bounds(segment_.size(), 0.0);
    for (std::size_t t = 0; t < used_; ++t) {
      std::size_t i = 0;
      for (std::size_t k = 0; k < segment_.size(); ++k) {
        const Eigen::Map<const Eigen::ArrayXd> x(stored_[t].data() + i, static_cast<Eigen::Index>(segment_[k]));
        i += segment_[k];
        if (x.size() == 0) continue;
        // NaN counts as infinite, so that the segment comes out NaN on every rank.
        const double b = x.isNaN().any() ? std::numeric_limits<double>::infinity() : x.abs().maxCoeff();
        bounds[k] = std::max(bounds[k], b);
      }
    }
    if (collective != nullptr) collective->MaxAll(bounds.data(), bounds.size());
    MakeGrids(bounds);
    for (std::size_t t = 0; t < used_; ++t) PreRound(stored_[t].data());
  }
  if (collective != nullptr) {
    buffer_.resize(2 * size_ + n_raw);
    std::copy(hi_.begin(), hi_.end(), buffer_.begin());
    std::copy(lo_.begin(), lo_.end(), buffer_.begin() + static_cast<std::ptrdiff_t>(size_));
    if (n_raw > 0) std::copy(raw, raw + n_raw, buffer_.begin() + static_cast<std::ptrdiff_t>(2 * size_));
    if (all) {
      collective->SumAll(buffer_.data(), buffer_.size());
    } else {
      collective->SumToRoot(buffer_.data(), buffer_.size());
    }
    std::copy(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(size_), hi_.begin());
    std::copy(buffer_.begin() + static_cast<std::ptrdiff_t>(size_),
              buffer_.begin() + static_cast<std::ptrdiff_t>(2 * size_), lo_.begin());
    if (n_raw > 0) std::copy(buffer_.begin() + static_cast<std::ptrdiff_t>(2 * size_), buffer_.end(), raw);
  }
  std::size_t i = 0;
  for (std::size_t k = 0; k < segment_.size(); ++k) {
    const bool finite = grid_[k].finite;
    for (const std::size_t end = i + segment_[k]; i < end; ++i)
      out[i] = finite ? hi_[i] + lo_[i] : std::numeric_limits<double>::quiet_NaN();
  }
  used_ = 0;
}

}  // namespace mfgp
