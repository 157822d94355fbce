// Convex-hull geometry of the learned style vectors: how far a style lies outside the hull of the
// learned values (a measure of extrapolation, in the synthesis reports), and the projection onto
// the simplex of convex weights.
#pragma once

#include <Eigen/Core>

namespace mfgp::synth {

// Distance from v to the convex hull of the rows of `points` (Euclidean): min ||P^T w - v|| over
// w >= 0, sum w = 1; 0 inside the hull. Exact for up to 12 points (the nearest point of every face,
// by least squares); beyond, accelerated projected gradient [Beck & Teboulle 2009] with the simplex
// projection of [Duchi et al. 2008], stopped by the Frank-Wolfe duality gap [Jaggi 2013].
double HullDistance(const Eigen::MatrixXd& points, const Eigen::VectorXd& v);
// Euclidean projection of u onto the probability simplex {w >= 0, sum w = 1} [Duchi et al. 2008].
Eigen::VectorXd ProjectToSimplex(const Eigen::VectorXd& u);

}  // namespace mfgp::synth
