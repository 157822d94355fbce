// The CDM step model (synth/step_model.h): the full bilinear and the separable fit.
#include <Eigen/Geometry>
#include <Eigen/QR>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "analysis/motion_checks.h"
#include "core/constants.h"
#include "core/error.h"
#include "mocap/amc.h"
#include "mocap/features.h"
#include "model/posterior.h"
#include "model/train.h"
#include "support/synth_fixtures.h"
#include "support/synthetic.h"
#include "support/test_paths.h"
#include "synth/contacts.h"
#include "synth/foot_lock.h"
#include "synth/synthesis.h"

using namespace mfgp;
using namespace mfgp::synth;
using namespace mfgp::analysis;

TEST_CASE("bilinear fit recovers a known W, and the full fit is minimum-norm when underdetermined", "[synthesis]") {
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  auto random = [&](int r, int c) {
    MatrixXd m(r, c);
    for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = n(rng);
    return m;
  };
  const MatrixXd w = random(3, 2);
  const MatrixXd s = random(20, 3), g = random(20, 2);
  VectorXd target(20);
  for (int k = 0; k < 20; ++k) target(k) = s.row(k) * w * g.row(k).transpose();
  const BilinearStepModel fit = FitBilinear(s, g, target);
  CHECK(fit.fit == StepFit::kFull);
  CHECK((fit.w - w).norm() < 1e-10);
  CHECK(fit.rank == 6);
  CHECK(fit.rms_residual < 1e-12);
  CHECK(std::abs(fit.Predict(s.row(3).transpose(), g.row(3).transpose()) - target(3)) < 1e-12);

  // 4 pairs, 6 unknowns: exact at the pairs, and vec(W) lies in the row space of the design.
  const BilinearStepModel few = FitFullBilinear(s.topRows(4), g.topRows(4), target.head(4));
  CHECK(few.rms_residual < 1e-12);
  MatrixXd design(4, 6);
  for (int k = 0; k < 4; ++k) {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 2; ++j) design(k, i * 2 + j) = s(k, i) * g(k, j);
    }
  }
  const MatrixXd wt = few.w.transpose();  // column-major storage of W^T = row-major vec(W)
  const VectorXd v = Eigen::Map<const VectorXd>(wt.data(), 6);
  const Eigen::HouseholderQR<MatrixXd> qr(design.transpose());
  const MatrixXd q = MatrixXd(qr.householderQ()).leftCols(4);
  CHECK((v - q * (q.transpose() * v)).norm() < 1e-10);
}

TEST_CASE("separable step fit: the paper's 6 of 9 subject-gait pairs fix a tempo x rate W and its missing pairs",
          "[synthesis]") {
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> positive(0.5, 2.0);
  for (int trial = 0; trial < 3; ++trial) {
    MatrixXd subjects(3, 3), gaits(3, 3);  // rows: learned vectors, not orthogonal
    for (Eigen::Index i = 0; i < 9; ++i) subjects.data()[i] = n(rng), gaits.data()[i] = n(rng);
    VectorXd tempo(3), rate(3);
    for (int i = 0; i < 3; ++i) tempo(i) = positive(rng), rate(i) = -0.2 * positive(rng);  // rates < 0, as learned
    const auto truth = [&](int si, int gi) { return tempo(si) * rate(gi); };
    // Observed as in configs/paper-train.json: subjects 0, 1 walk (0) and run (1); subject 2 walks
    // and strides (2). Missing: (0, 2), (1, 2), (2, 1).
    const int observed[6][2] = {{0, 0}, {0, 1}, {1, 0}, {1, 1}, {2, 0}, {2, 2}};
    MatrixXd s(6, 3), g(6, 3);
    VectorXd target(6);
    for (int k = 0; k < 6; ++k) {
      s.row(k) = subjects.row(observed[k][0]);
      g.row(k) = gaits.row(observed[k][1]);
      target(k) = truth(observed[k][0], observed[k][1]);
    }
    const BilinearStepModel fit = FitBilinear(s, g, target);
    const BilinearStepModel full = FitFullBilinear(s, g, target);
    INFO("trial " << trial);
    CHECK(fit.fit == StepFit::kSeparable);
    CHECK(fit.rank == 6);
    CHECK(fit.rms_residual < 1e-12);
    CHECK(full.rms_residual < 1e-12);  // the full fit is exact at the pairs too...
    double full_error = 0;
    for (const auto& [si, gi] : {std::pair{0, 2}, std::pair{1, 2}, std::pair{2, 1}}) {
      const VectorXd sv = subjects.row(si).transpose(), gv = gaits.row(gi).transpose();
      CHECK(std::abs(fit.Predict(sv, gv) - truth(si, gi)) < 1e-12);
      full_error = std::max(full_error, std::abs(full.Predict(sv, gv) - truth(si, gi)));
    }
    CHECK(full_error > 1e-3);  // ...but not at the missing ones
    // With noise: least squares on log |dtheta| = log tempo + log rate, so the log residuals sum
    // to zero over each subject's clips and over each gait's (the normal equations).
    VectorXd noisy = target;
    for (int k = 0; k < 6; ++k) noisy(k) *= std::exp(0.05 * n(rng));
    const BilinearStepModel rough = FitSeparable(s, g, noisy);
    CHECK(rough.rms_residual > 1e-6);  // 6 clips, 5 free effects: one residual degree of freedom
    VectorXd by_subject = VectorXd::Zero(3), by_gait = VectorXd::Zero(3);
    for (int k = 0; k < 6; ++k) {
      const double r = std::log(rough.Predict(s.row(k).transpose(), g.row(k).transpose()) / noisy(k));
      by_subject(observed[k][0]) += r;
      by_gait(observed[k][1]) += r;
    }
    CHECK(by_subject.cwiseAbs().maxCoeff() < 1e-12);
    CHECK(by_gait.cwiseAbs().maxCoeff() < 1e-12);
    // Rates of both signs: no log, the minimum-norm full W.
    VectorXd mixed = target;
    mixed(5) = -mixed(5);
    CHECK(FitBilinear(s, g, mixed).fit == StepFit::kFull);
    CHECK_THROWS_WITH(FitSeparable(s, g, mixed), Catch::Contains("one sign"));
    for (const auto& fitter : {FitBilinear, FitFullBilinear, FitSeparable})
      CHECK_THROWS_WITH(fitter(s.topRows(5), g, target), Catch::Contains("mismatched or empty inputs"));
  }
}
