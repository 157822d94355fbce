// The GP posterior (model/posterior.h): block extension against a from-scratch factorisation, mean
// and variance against the dense formulas, conditioning reproducing observed frames, and the
// gradients of the conditional likelihoods by central differences.
#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <catch2/catch.hpp>
#include <random>

#include "core/error.h"
#include "model/posterior.h"
#include "support/fd_check.h"
#include "support/random.h"
#include "support/synthetic.h"

using namespace mfgp;
using namespace mfgp::model;
using mfgp::testing::CheckGradient;
using mfgp::testing::TrainedVariant;

namespace {

MatrixXd Random(int r, int c, std::mt19937* rng, double scale = 1.0) {
  return mfgp::testing::RandomMatrix(r, c, *rng, scale);
}

// k new frames of a model: random style vectors near the learned ones and random content.
Inputs RandomFrames(const Model& m, int k, std::mt19937* rng) {
  std::vector<VectorXd> style(m.config.factors.size());
  const int cf = m.config.ContentFactor();
  for (std::size_t f = 0; f < style.size(); ++f) {
    if (static_cast<int>(f) != cf)
      style[f] = m.factors[f].latent.row(0).transpose() + Random(m.config.factors[f].dim, 1, rng, 0.3);
  }
  const int q = m.ContentDim();
  return FrameInputs(m, style, Random(k, q, rng, 0.7));
}

Eigen::VectorXd Flat(const Inputs& inputs) {
  Eigen::Index n = 0;
  for (const MatrixXd& x : inputs) n += x.size();
  Eigen::VectorXd v(n);
  n = 0;
  for (const MatrixXd& x : inputs) {
    v.segment(n, x.size()) = Eigen::Map<const Eigen::VectorXd>(x.data(), x.size());
    n += x.size();
  }
  return v;
}

Inputs Unflat(const Eigen::VectorXd& v, const Inputs& shape) {
  Inputs out = shape;
  Eigen::Index n = 0;
  for (MatrixXd& x : out) {
    x = Eigen::Map<const MatrixXd>(v.data() + n, x.rows(), x.cols());
    n += x.size();
  }
  return out;
}

Inputs Join(const Inputs& a, const Inputs& b) {
  Inputs out(a.size());
  for (std::size_t f = 0; f < a.size(); ++f) {
    out[f].resize(a[f].rows() + b[f].rows(), a[f].cols());
    out[f] << a[f], b[f];
  }
  return out;
}

}  // namespace

TEST_CASE("conditioning extends the factorisation: equal to a from-scratch Cholesky of the augmented kernel",
          "[posterior]") {
  std::mt19937 rng(3);
  for (const char* variant : {"cdm-style", "gpdm-style", "gpdm"}) {
    const Model m = TrainedVariant(variant, 10, 4, 20);
    JitterLog jitter;
    MappingPosterior post(m, &jitter);
    const Inputs a = RandomFrames(m, 5, &rng), b = RandomFrames(m, 3, &rng);
    const MatrixXd ya = Random(5, 4, &rng), yb = Random(3, 4, &rng);
    post.Condition(a, ya, &jitter);
    post.Condition(b, yb, &jitter);
    // From scratch: K over training + a + b.
    const Inputs all = Join(Join(TrainingInputs(m), a), b);
    MatrixXd y(m.data.y.rows() + 8, 4);
    y << m.data.y, ya, yb;
    const ProductCovariance k(m);
    MatrixXd kk = k.Cross(all, all);
    kk.diagonal().array() += 1.0 / m.hyper.beta;
    const Eigen::LLT<MatrixXd> llt(kk);
    REQUIRE(llt.info() == Eigen::Success);
    const MatrixXd l = llt.matrixL();
    INFO(variant);
    CHECK(post.gp().size() == m.data.num_points() + 8);
    CHECK((post.gp().factor() - l).cwiseAbs().maxCoeff() < 1e-10);
    CHECK((post.gp().weights() - llt.solve(y)).cwiseAbs().maxCoeff() <
          1e-8 * std::max(1.0, llt.solve(y).cwiseAbs().maxCoeff()));
    CHECK(jitter.events == 0);
  }
}

TEST_CASE("posterior mean and variance equal the dense formulas [WFH07 eq. 6-7]", "[posterior]") {
  std::mt19937 rng(5);
  const Model m = TrainedVariant("gpdm-style", 10, 4, 20);
  JitterLog jitter;
  MappingPosterior post(m, &jitter);
  const Inputs given = RandomFrames(m, 4, &rng);
  const MatrixXd y_given = Random(4, 4, &rng);
  post.Condition(given, y_given, &jitter);
  const Inputs q = RandomFrames(m, 6, &rng);
  const Posterior p = post.At(q);
  // Dense: K^-1 by LU, kernel of eq. 15 with w_d.
  const Inputs all = Join(TrainingInputs(m), given);
  const ProductCovariance k(m);
  MatrixXd kk = k.Cross(all, all);
  kk.diagonal().array() += 1.0 / m.hyper.beta;
  const MatrixXd kinv = kk.inverse();
  MatrixXd y(m.data.y.rows() + 4, 4);
  y << m.data.y, y_given;
  const MatrixXd ks = k.Cross(q, all);
  const MatrixXd mean = ks * kinv * y;
  const VectorXd kss = k.Cross(q, q).diagonal();
  CHECK((p.mean - mean).cwiseAbs().maxCoeff() < 1e-9);
  for (int i = 0; i < 6; ++i) {
    const double f_var = kss[i] - ks.row(i).dot(kinv * ks.row(i).transpose());
    for (int d = 0; d < 4; ++d) {
      CHECK(p.variance(i, d) == Approx(f_var / (m.hyper.w[d] * m.hyper.w[d])).margin(1e-10));
      CHECK(p.noise[d] == Approx(1.0 / (m.hyper.beta * m.hyper.w[d] * m.hyper.w[d])));
    }
  }
  CHECK((p.PredictiveVariance() - (p.variance.rowwise() + p.noise.transpose())).norm() == 0.0);
  // Mean-only and one-column queries agree with the full one.
  CHECK((post.At(q, false).mean - p.mean).norm() < 1e-12);
  CHECK((post.At(q, false, 2).mean.col(0) - p.mean.col(2)).norm() < 1e-12);
  CHECK(post.At(q, false).variance.size() == 0);
  CHECK_THROWS_WITH(post.At({q[0]}), Catch::Matchers::Contains("one input matrix per factor"));
}

TEST_CASE("with small noise the posterior mean at a conditioned frame's own input reproduces the frame",
          "[posterior]") {
  std::mt19937 rng(7);
  Model m = TrainedVariant("cdm-style", 10, 4, 20);
  m.hyper.beta = 1e8;
  JitterLog jitter;
  MappingPosterior post(m, &jitter);
  const Inputs given = RandomFrames(m, 5, &rng);
  const MatrixXd y_given = Random(5, 4, &rng);
  const double before = (post.At(given, false).mean - y_given).cwiseAbs().maxCoeff();
  post.Condition(given, y_given, &jitter);
  const double after = (post.At(given, false).mean - y_given).cwiseAbs().maxCoeff();
  INFO("max error before conditioning " << before << ", after " << after);
  CHECK(before > 0.1);
  CHECK(after < 1e-3);
  // And the variance there falls to about the noise.
  CHECK(post.At(given).variance.maxCoeff() < 1e-4);
}

TEST_CASE("FramesNll gradient wrt every factor's inputs matches central differences", "[grad][posterior]") {
  std::mt19937 rng(9);
  for (const char* variant : {"cdm-style", "gpdm-style"}) {
    const Model m = TrainedVariant(variant, 10, 4, 20);
    JitterLog jitter;
    MappingPosterior post(m, &jitter);
    post.Condition(RandomFrames(m, 3, &rng), Random(3, 4, &rng), &jitter);
    for (int trial = 0; trial < 3; ++trial) {
      const Inputs x = RandomFrames(m, 4, &rng);
      const MatrixXd y = Random(4, 4, &rng);
      for (bool at_mean : {false, true}) {
        Inputs d;
        post.FramesNll(x, at_mean ? nullptr : &y, &d, &jitter);
        const auto r = CheckGradient(
            [&](const Eigen::VectorXd& v) {
              return post.FramesNll(Unflat(v, x), at_mean ? nullptr : &y, nullptr, &jitter);
            },
            Flat(x), Flat(d), 1e-5);
        INFO(variant << (at_mean ? " (poses at their mean)" : " (given poses)") << " trial " << trial << "\n"
                     << r.report);
        CHECK(r.max_relative_error < 1e-5);
      }
    }
  }
}

TEST_CASE("IndependentFramesNll: the sum of single-frame FramesNll, and its gradient", "[grad][posterior]") {
  std::mt19937 rng(19);
  for (const char* variant : {"cdm-style", "gpdm-style", "bgpdm"}) {
    const Model m = TrainedVariant(variant, 10, 4, 20);
    JitterLog jitter;
    MappingPosterior post(m, &jitter);
    post.Condition(RandomFrames(m, 3, &rng), Random(3, 4, &rng), &jitter);
    for (int trial = 0; trial < 3; ++trial) {
      const Inputs x = RandomFrames(m, 5, &rng);
      const MatrixXd y = Random(5, 4, &rng);
      for (bool at_mean : {false, true}) {
        double sum = 0.0;
        for (int t = 0; t < 5; ++t) {
          Inputs one;
          for (const MatrixXd& f : x) one.push_back(f.row(t));
          const MatrixXd yt = y.row(t);
          sum += post.FramesNll(one, at_mean ? nullptr : &yt, nullptr, &jitter);
        }
        Inputs d;
        const double value = post.IndependentFramesNll(x, at_mean ? nullptr : &y, &d, &jitter);
        INFO(variant << (at_mean ? " (poses at their mean)" : " (given poses)") << " trial " << trial);
        CHECK(value == Approx(sum).epsilon(1e-10));
        const auto r = CheckGradient(
            [&](const Eigen::VectorXd& v) {
              return post.IndependentFramesNll(Unflat(v, x), at_mean ? nullptr : &y, nullptr, &jitter);
            },
            Flat(x), Flat(d), 1e-5);
        INFO(r.report);
        CHECK(r.max_relative_error < 1e-5);
      }
    }
    CHECK(jitter.events == 0);
  }
}

TEST_CASE("dynamics posterior: extension, mean step and transition gradient", "[grad][posterior]") {
  std::mt19937 rng(13);
  const Model m = TrainedVariant("gpdm-style", 10, 4, 20);
  JitterLog jitter;
  DynamicsPosterior dyn(m, &jitter);
  const MatrixXd trajectory = Random(6, 3, &rng, 0.5);
  const Eigen::RowVectorXd x0 = trajectory.row(2);
  const Eigen::RowVectorXd before = dyn.MeanStep(x0);
  dyn.Condition(trajectory, &jitter);
  CHECK(dyn.gp().size() == m.data.num_points() - 4 + 5);  // 4 clips' transitions plus 5 new
  // The mean step at an observed input moves towards its observed successor.
  const Eigen::RowVectorXd after = dyn.MeanStep(x0);
  CHECK((after - trajectory.row(3)).norm() < (before - trajectory.row(3)).norm());
  for (int trial = 0; trial < 3; ++trial) {
    const MatrixXd x_in = Random(4, 3, &rng, 0.5), x_out = Random(4, 3, &rng, 0.5);
    MatrixXd d_in, d_out;
    dyn.TransitionNll(x_in, x_out, &d_in, &d_out, &jitter);
    Eigen::VectorXd p(24), g(24);
    p << Eigen::Map<const Eigen::VectorXd>(x_in.data(), 12), Eigen::Map<const Eigen::VectorXd>(x_out.data(), 12);
    g << Eigen::Map<const Eigen::VectorXd>(d_in.data(), 12), Eigen::Map<const Eigen::VectorXd>(d_out.data(), 12);
    const auto r = CheckGradient(
        [&](const Eigen::VectorXd& v) {
          return dyn.TransitionNll(Eigen::Map<const MatrixXd>(v.data(), 4, 3),
                                   Eigen::Map<const MatrixXd>(v.data() + 12, 4, 3), nullptr, nullptr, &jitter);
        },
        p, g, 1e-4);
    INFO(r.report);
    // The conditional covariance cancels to about 1/a4, so its values carry roundoff: 5e-4.
    CHECK(r.max_relative_error < 5e-4);
  }
}

TEST_CASE("a covariance that is not positive definite even with jitter is a numerical error", "[posterior][bad]") {
  const Model m = TrainedVariant("cdm-style", 10, 4, 5);
  Model broken = m;
  broken.hyper.beta = -1.0;  // noise variance -1: K has negative eigenvalues
  JitterLog jitter;
  CHECK_THROWS_WITH(MappingPosterior(broken, &jitter), Catch::Matchers::Contains("Cholesky factorisation failed"));
}

TEST_CASE("a query of the wrong shape is an internal error (a bug of the caller inside mfgp), not a usage error",
          "[posterior]") {
  const Model m = mfgp::testing::TrainedVariant("gpdm-style", 8, 4, 10);
  JitterLog jitter;
  const MappingPosterior mapping(m, &jitter);
  Inputs bad = TrainingInputs(m);
  bad[2] = MatrixXd::Zero(bad[2].rows(), 2);  // content of 2 columns for a 3-D content
  try {
    mapping.At(bad);
    FAIL("accepted");
  } catch (const mfgp::Error& e) {
    CHECK(e.kind() == mfgp::ErrorKind::kInternal);
    CHECK_THAT(e.message(), Catch::Contains("inputs of factor 'content' have the wrong shape"));
  }
}
