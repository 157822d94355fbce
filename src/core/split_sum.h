// Sums over clips whose bits depend neither on the order of the terms nor on how the clips are
// split among processes, so that a training shared over P ranks is the one-process training to
// the last bit (docs/mpi.md).
//
// Pre-rounding (Demmel & Nguyen, "Fast reproducible floating-point summation", ARITH 2013): with a
// bound B >= |x| on every term's value and at most C terms, E = ceil(log2(C B)) + 2 and
// sigma = 1.5 2^E, the high part hi(x) = (sigma + x) - sigma is x rounded to a multiple of
// 2^(E-52). Any sum of at most C such parts is a multiple of 2^(E-52) below 2^(E+1) in magnitude,
// so it is exact in double: every order and every grouping (a rank's partial sum, then MPI's
// reduction of the partials) gives the same bits. The remainder x - hi(x) is exact and is
// pre-rounded the same way on a second grid 2^(E2-52), E2 = E - 53 + ceil(log2 C) + 2; what falls
// below that grid is dropped, an error below C^2 2^(E-104) ~ 2^-90 C B for C <= 2^12 terms (far
// below the rounding of a double sum). The result is hi-sum + lo-sum, rounded once.
//
// A sum has segments, each with its own bound (the gradient of a noise level and of an inducing
// input differ by orders of magnitude). The bound of a segment is the largest |x| over every
// term of every rank: the caller gives it (the statistics, from a priori bounds) or the terms are
// kept and it is measured (Stored). Either way the ranks take the maximum together (MaxAll, exact)
// before any term is pre-rounded. A non-finite bound makes the whole segment NaN on every rank.
#pragma once

#include <cstddef>
#include <vector>

#include "core/collective.h"

namespace mfgp {

class SplitSum {
 public:
  // Segments of the given sizes; `terms` is the most terms any one value receives over all the
  // ranks (the same on every rank).
  void Reset(const std::vector<std::size_t>& segments, int terms);
  std::size_t size() const { return size_; }

  // Streaming: every segment's bound (this rank's; the maximum over the ranks is taken here, one
  // collective), then Add each term as it is made. All ranks call it together.
  void SetBounds(std::vector<double> bounds, Collective* collective);
  void Add(const double* term);

  // Stored: a zeroed term of size() values to fill, kept until Finish, which measures the bounds.
  double* NewTerm();

  // The sums over every rank's terms into `out` (size() values): on every rank (`all`) or on the
  // root only (the others' `out` is unspecified). `raw` values (n_raw, may be 0) travel in the same
  // collective and are summed as they are: values that are non-zero on one rank only (a clip's own
  // latents), whose sum with the others' zeros is exact. Without a collective, one process: the
  // same arithmetic. All ranks call it together.
  void Finish(Collective* collective, bool all, double* out, double* raw = nullptr, std::size_t n_raw = 0);

 private:
  struct Grid {
    double sigma_hi = 0, sigma_lo = 0;
    bool finite = true;
  };
  void MakeGrids(const std::vector<double>& bounds);
  void PreRound(const double* term);

  std::vector<std::size_t> segment_;  // segment sizes
  std::size_t size_ = 0;
  int terms_ = 1;
  std::vector<Grid> grid_;
  bool streaming_ = false;
  std::vector<double> hi_, lo_, buffer_;
  std::vector<std::vector<double>> stored_;
  std::size_t used_ = 0;  // stored terms in use
};

}  // namespace mfgp
