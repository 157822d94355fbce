// mfgp-bench: performance figures, printed (not timed tests).
//   parse : read + parse every ASF and AMC in the data folder and compute their 89-D features
//   rates : the machine's dense rates with Eigen (GEMM and Cholesky, GFlop/s)
//   eval  : time per objective + gradient evaluation at N = 314, 1000, 2000 (D = 89) next to the
//           floor = flops the evaluation needs / the measured rates
//   train : the five paper variants trained on the paper's clips (iterations, objective, seconds)
//   sparse: time per evaluation of the inducing-point models (vfe; --inducing M) at N = --sparse-sizes
//           (synthetic, D = 89), next to the exact model where N <= 5000, the flops of the sparse
//           evaluation over the measured rates, and the process's peak RSS so far
//   mpi   : under mpirun -np P (a build with MFGP_MPI=ON): the shared vfe objective + gradient
//           (model/shared_training.h) on P ranks, one thread each, at N = --sizes (default 20000
//           and 100000 synthetic frames, D = 89) and M = --inducing (default 200): time per
//           evaluation, the one-process time of the same objective, the parallel efficiency
//           t_1 / (P t_P), and the bytes the root moves per evaluation
// `--json` prints every row as one JSON list.
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <vector>

#include "cli_common.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "io/clip_list.h"
#include "io/config_json.h"
#include "io/data_root.h"
#include "io/training_set.h"
#include "mocap/amc.h"
#include "mocap/features.h"
#include "model/init.h"
#include "model/objective.h"
#include "model/train.h"
#include "synth/generate.h"
#if MFGP_HAVE_MPI
#include <mpi.h>

#include <thread>

#include "model/shared_training.h"
#include "mpi/mpi_collective.h"
#endif

namespace fs = std::filesystem;
using namespace mfgp;
using Clock = std::chrono::steady_clock;
using nlohmann::ordered_json;

namespace {

double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// ---- parse ---------------------------------------------------------------------------------
ordered_json RunParse(const std::string& root, int repeats) {
  std::map<std::string, std::vector<std::string>> by_subject;  // asf -> amcs
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (entry.path().extension() == ".amc") {
      const std::string subject = entry.path().parent_path().filename().string();
      by_subject[(entry.path().parent_path() / (subject + ".asf")).string()].push_back(entry.path().string());
    }
  }
  double best = 1e300;
  ordered_json row;
  for (int r = 0; r < repeats; ++r) {
    int clips = 0;
    long frames = 0, bytes = 0;
    double read_s = 0, parse_s = 0, features_s = 0;
    for (auto& [asf, amcs] : by_subject) {
      std::sort(amcs.begin(), amcs.end());
      const mocap::Skeleton skeleton = mocap::LoadSkeleton(asf);
      for (const std::string& amc : amcs) {
        const auto t0 = Clock::now();
        const std::string text = ReadFile(amc);
        const auto t1 = Clock::now();
        const mocap::Motion motion = mocap::ParseAmc(text, amc, skeleton);
        const auto t2 = Clock::now();
        const mocap::EncodedClip enc = mocap::EncodeFeatures(skeleton, motion);
        const auto t3 = Clock::now();
        read_s += Seconds(t0, t1);
        parse_s += Seconds(t1, t2);
        features_s += Seconds(t2, t3);
        frames += motion.num_frames();
        bytes += static_cast<long>(text.size());
        clips += enc.features.rows() > 0 ? 1 : 0;
      }
    }
    const double total = read_s + parse_s + features_s;
    if (total < best) {
      best = total;
      row = {{"benchmark", "parse"},     {"clips", clips},
             {"frames", frames},         {"megabytes", static_cast<double>(bytes) / 1e6},
             {"read_s", read_s},         {"parse_s", parse_s},
             {"features_s", features_s}, {"total_s", total}};
    }
  }
  return row;
}

// ---- rates ---------------------------------------------------------------------------------
struct Rates {
  double gemm_gflops = 0, chol_gflops = 0;
};

Rates MeasureRates(int n) {
  std::mt19937 rng(1);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd a(n, n), b(n, n), c(n, n);
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    a.data()[i] = g(rng);
    b.data()[i] = g(rng);
  }
  Rates r;
  double best = 1e300;
  for (int k = 0; k < 5; ++k) {
    const auto t0 = Clock::now();
    c.noalias() = a * b;
    best = std::min(best, Seconds(t0, Clock::now()));
  }
  r.gemm_gflops = 2.0 * n * n * static_cast<double>(n) / best / 1e9;
  Eigen::MatrixXd spd = a * a.transpose();
  spd.diagonal().array() += n;
  best = 1e300;
  for (int k = 0; k < 5; ++k) {
    Eigen::MatrixXd m = spd;
    const auto t0 = Clock::now();
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(m);
    best = std::min(best, Seconds(t0, Clock::now()));
    if (llt.info() != Eigen::Success) std::abort();
  }
  r.chol_gflops = n * n * static_cast<double>(n) / 3.0 / best / 1e9;
  return r;
}

// ---- eval ----------------------------------------------------------------------------------
// Synthetic training set of N frames, D outputs: clips of 50 frames, 3 subjects x 3 gaits.
model::TrainingData SyntheticData(int n, int d) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<model::ClipFeatures> clips;
  for (int start = 0, c = 0; start < n; ++c) {
    const int len = std::min(50, n - start);
    model::ClipFeatures cf;
    cf.name = "clip" + std::to_string(c);
    cf.labels = {{"subject", std::to_string(c % 3)}, {"gait", std::to_string((c / 3) % 3)}};
    cf.features.resize(len, d);
    for (int t = 0; t < len; ++t) {
      for (int k = 0; k < d; ++k) cf.features(t, k) = std::sin(0.2 * t + 0.1 * k + c) + 0.1 * g(rng);
    }
    clips.push_back(cf);
    start += len;
  }
  return model::BuildTrainingData(clips, 0.05);
}

model::ModelConfig BenchModel(const std::string& name) {
  model::ModelConfig c;
  c.name = name;
  const bool style = name != "gplvm-rbf" && name != "gpdm";
  if (style) {
    c.factors.push_back({"subject", model::Tie::Label("subject"), model::KernelType::kLinear, 3, 1.0, true});
    c.factors.push_back({"gait", model::Tie::Label("gait"), model::KernelType::kLinear, 3, 1.0, true});
  }
  const bool cdm = name == "cdm-style";
  c.factors.push_back({"content", model::Tie::Frame(), model::KernelType::kRbf, cdm ? 2 : 3, 1.0, true});
  if (name == "gpdm" || name == "gpdm-style") {
    c.dynamics.type = model::DynamicsType::kGpdm;
    c.dynamics.learn_alpha = true;
  } else if (cdm) {
    c.dynamics.type = model::DynamicsType::kCdm;
  }
  return c;
}

// Flops an objective + gradient evaluation needs (the minimum of its dense algebra): Cholesky
// n^3/3, inverse from the factor 2n^3/3 (LAPACK potri), K^-1 Y 2n^2 D, (K^-1 Y W)(.)^T n^2 D, and
// per factor the kernel and its contraction (~ (4 q + 6) n^2); the same for the dynamics.
struct Flops {
  double cholesky = 0, other = 0;
};
Flops EvalFlops(const model::Model& m) {
  Flops f;
  const double n = m.data.num_points(), d = m.data.num_dims();
  f.cholesky = n * n * n / 3.0;
  f.other = 2.0 * n * n * n / 3.0 + 3.0 * n * n * d;
  for (const model::FactorConfig& fc : m.config.factors) f.other += (4.0 * fc.dim + 6.0) * n * n;
  if (m.config.dynamics.type == model::DynamicsType::kGpdm) {
    const double nx = n - static_cast<double>(m.data.clips.size());
    const double q = m.ContentDim();
    f.cholesky += nx * nx * nx / 3.0;
    f.other += 2.0 * nx * nx * nx / 3.0 + 3.0 * nx * nx * q + (4.0 * q + 10.0) * nx * nx;
  }
  return f;
}

// Timings of an objective + gradient evaluation at p. The first evaluation pays for its memory:
// every M x N temporary is a fresh page the kernel must fault in, and the heap settles only after
// the second evaluation (measured at N = 20000, M = 200: 276, 202, 197, 194 ms). Training runs
// thousands of evaluations, so the steady state is the median of `repeats` evaluations after two
// warm-ups; the first one is reported beside it, with the minor page faults of a steady one.
struct EvalTiming {
  double cold_ms = 0.0;          // the first evaluation
  double ms = 0.0;               // median after two warm-ups
  double faults_per_eval = 0.0;  // minor page faults per steady evaluation
};

long MinorFaults() {
  struct rusage u {};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt;
}

EvalTiming TimeEvaluations(const model::MfgpObjective& objective, const Eigen::VectorXd& p, int repeats) {
  Eigen::VectorXd g;
  EvalTiming t;
  auto t0 = Clock::now();
  objective.Evaluate(p, &g, nullptr);
  t.cold_ms = Seconds(t0, Clock::now()) * 1e3;
  objective.Evaluate(p, &g, nullptr);
  std::vector<double> times;
  const long faults0 = MinorFaults();
  for (int r = 0; r < repeats; ++r) {
    t0 = Clock::now();
    objective.Evaluate(p, &g, nullptr);
    times.push_back(Seconds(t0, Clock::now()) * 1e3);
  }
  t.faults_per_eval = static_cast<double>(MinorFaults() - faults0) / repeats;
  std::sort(times.begin(), times.end());
  t.ms = times[times.size() / 2];
  return t;
}

ordered_json RunEval(int n, const std::string& name, const Rates& rates, int repeats) {
  const model::TrainingData data = SyntheticData(n, mocap::kNumFeatures);
  const model::Model m =
      model::InitialModel(BenchModel(name), data, std::vector<std::string>(mocap::kNumFeatures, "f"), 1);
  const model::MfgpObjective objective(m);
  const EvalTiming t = TimeEvaluations(objective, objective.layout().Pack(m), repeats);
  const double ms = t.ms;
  const Flops f = EvalFlops(m);
  const double floor_ms = (f.cholesky / (rates.chol_gflops * 1e9) + f.other / (rates.gemm_gflops * 1e9)) * 1e3;
  return {{"benchmark", "eval"},
          {"N", n},
          {"D", mocap::kNumFeatures},
          {"model", name},
          {"parameters", objective.NumParameters()},
          {"ms_per_eval", ms},
          {"cold_ms", t.cold_ms},
          {"floor_ms", floor_ms},
          {"ratio_to_floor", ms / floor_ms},
          {"gflop", (f.cholesky + f.other) / 1e9}};
}

// ---- sparse --------------------------------------------------------------------------------
// Flops of one sparse evaluation (sparse.h, vfe), per its dense operations: V = L_uu^-1 K_uf
// (2 M^2 N), the rank-N update B = I + beta V V^T (M^2 N), the product P K_uf of dL/dK_uf
// (2 M^2 N), four M x N x D products (V Y, V^T B^-1 V Y, V alpha, the rank-D update of dL/dK_uf:
// 2 M N D each), the M x M algebra (~ 4 M^3), and per factor the cross kernel and its two-sided
// contraction (~ (6 q + 10) M N); the same for the GPDM's dynamics with D -> q.
double SparseFlops(const model::Model& m) {
  const double n = m.data.num_points(), d = m.data.num_dims();
  const double mm = m.config.approximation.inducing;
  double f = 5.0 * mm * mm * n + 8.0 * mm * n * d + 4.0 * mm * mm * mm;
  for (const model::FactorConfig& fc : m.config.factors) f += (6.0 * fc.dim + 10.0) * mm * n;
  if (m.config.dynamics.type == model::DynamicsType::kGpdm) {
    const double md = static_cast<double>(m.dynamics_inducing.rows()), q = m.ContentDim();
    f += 5.0 * md * md * n + 8.0 * md * n * q + 4.0 * md * md * md + (12.0 * q + 20.0) * md * n;
  }
  return f;
}

double PeakRssMb() {
  struct rusage u {};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

ordered_json RunSparseEval(int n, int inducing, const std::string& name, const Rates& rates, int repeats,
                           model::Approximation type) {
  const model::TrainingData data = SyntheticData(n, mocap::kNumFeatures);
  model::ModelConfig config = BenchModel(name);
  config.approximation.type = type;
  config.approximation.inducing = inducing;
  config.approximation.init = model::InducingInit::kSubset;
  const auto t_init = Clock::now();
  const model::Model m = model::InitialModel(config, data, std::vector<std::string>(mocap::kNumFeatures, "f"), 1);
  const double init_s = Seconds(t_init, Clock::now());
  const model::MfgpObjective objective(m);
  const EvalTiming t = TimeEvaluations(objective, objective.layout().Pack(m), repeats);
  const double ms = t.ms;
  const double flops = SparseFlops(m);
  const double floor_ms = flops / (rates.gemm_gflops * 1e9) * 1e3;
  return {{"benchmark", "sparse"},
          {"N", n},
          {"M", inducing},
          {"model", name},
          {"approximation", model::ApproximationName(type)},
          {"parameters", objective.NumParameters()},
          {"ms_per_eval", ms},
          {"cold_ms", t.cold_ms},
          {"faults_per_eval", t.faults_per_eval},
          {"us_per_eval_per_N", ms * 1e3 / n},
          {"floor_ms", floor_ms},
          {"ratio_to_floor", ms / floor_ms},
          {"gflop", flops / 1e9},
          {"init_s", init_s},
          {"peak_rss_mb", PeakRssMb()}};
}

#if MFGP_HAVE_MPI
// ---- mpi -----------------------------------------------------------------------------------
// Every rank builds the same model; the ranks evaluate the shared objective in lockstep (as the
// other ranks of a training do, without the root's broadcast of the parameters: N q + 2 doubles,
// counted in bytes_per_eval from the layout). Timed on the root: the median of `repeats` after two
// warm-ups. The one-process time is the root's alone, the other ranks waiting (idle, not computing).
ordered_json RunMpi(Collective* collective, int n, int inducing, const std::string& name, int repeats) {
  const model::TrainingData data = SyntheticData(n, mocap::kNumFeatures);
  model::ModelConfig config = BenchModel(name);
  config.approximation.type = model::Approximation::kVfe;
  config.approximation.inducing = inducing;
  config.approximation.init = model::InducingInit::kSubset;
  const model::Model m = model::InitialModel(config, data, std::vector<std::string>(mocap::kNumFeatures, "f"), 1);
  const model::ObjectiveShare share = model::ShareClips(data.clips, collective);
  const model::MfgpObjective shared(m, &share);
  const Eigen::VectorXd p = shared.layout().Pack(m);
  // The one-process time: the root alone, the others asleep in a non-blocking barrier (a rank
  // waiting in a blocking collective spins on its core and slows the root's memory traffic).
  double one_ms = 0;
  MPI_Request request;
  if (collective->root()) {
    const model::MfgpObjective single(m);
    one_ms = TimeEvaluations(single, p, repeats).ms;
    MPI_Ibarrier(MPI_COMM_WORLD, &request);  // a non-blocking barrier matches only its kind
    MPI_Wait(&request, MPI_STATUS_IGNORE);
  } else {
    MPI_Ibarrier(MPI_COMM_WORLD, &request);
    for (int done = 0; !done;) {
      MPI_Test(&request, &done, MPI_STATUS_IGNORE);
      if (!done) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  Eigen::VectorXd g;
  shared.EvaluateShare(p, &g, nullptr);
  shared.EvaluateShare(p, &g, nullptr);
  std::vector<double> times;
  const double bytes0 = collective->bytes();
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    shared.EvaluateShare(p, &g, nullptr);
    times.push_back(Seconds(t0, Clock::now()) * 1e3);
  }
  const double sums = (collective->bytes() - bytes0) / repeats;
  const double gradient = 8.0 * (static_cast<double>(p.size()) + 3);    // the final reduction: terms, gradient
  const double parameters = 8.0 * (static_cast<double>(p.size()) + 2);  // the root's broadcast in training
  std::sort(times.begin(), times.end());
  const double ms = times[times.size() / 2];
  const int ranks = collective->ranks();
  const model::ClipRows& first = data.clips[static_cast<std::size_t>(share.first_clip)];
  const model::ClipRows& last = data.clips[static_cast<std::size_t>(share.end_clip - 1)];
  return {{"benchmark", "mpi"},
          {"N", n},
          {"M", inducing},
          {"model", name},
          {"ranks", ranks},
          {"root_frames", last.start + last.length - first.start},
          {"ms_per_eval", ms},
          {"one_process_ms", one_ms},
          {"efficiency", one_ms / (ranks * ms)},
          {"bytes_per_eval", sums + parameters},
          {"statistics_bytes", sums - gradient},
          {"gradient_bytes", gradient},
          {"parameter_bytes", parameters}};
}
#endif

// ---- train ---------------------------------------------------------------------------------
ordered_json RunTrain(const std::string& root, const std::string& variant) {
  const io::ConfigFile config = io::LoadConfig(std::string(MFGP_SOURCE_DIR) + "/configs/" + variant + ".json");
  const io::LoadedTrainingSet loaded = io::LoadTrainingSet(
      io::LoadClipList(std::string(MFGP_SOURCE_DIR) + "/configs/paper-train.json"), root, config.model.std_floor);
  const model::TrainingData& data = loaded.data;
  const auto t0 = Clock::now();
  const model::TrainResult r = model::Train(config.model, data, mocap::FeatureNames(), config.train, {});
  const double s = Seconds(t0, Clock::now());
  const model::TrainSummary& sum = r.model.summary;
  return {{"benchmark", "train"},
          {"N", data.num_points()},
          {"model", variant},
          {"iterations", sum.iterations},
          {"evaluations", sum.evaluations},
          {"converged", sum.converged},
          {"final_objective", sum.final_objective},
          {"seconds", s},
          {"ms_per_eval", 1e3 * s / std::max(1, sum.evaluations)},
          {"termination", sum.termination}};
}

// ---- synth ---------------------------------------------------------------------------------
// mfgp-synth generate's work on the paper's stylistic CDM (trained here on the real clips):
// synthesis of M frames (one pose prediction per frame; a transition also needs the cycle mean
// of the vertical velocity at 64 phases per frame), then decoding + checks. Floor: the Cholesky of
// K, K^-1 Y (2 N^2 D) and the mean rows (2 M N D; transition + 2 (64 M) N).
std::vector<ordered_json> RunSynth(const std::string& root, const Rates& rates, int repeats) {
  const io::ConfigFile config = io::LoadConfig(std::string(MFGP_SOURCE_DIR) + "/configs/cdm-style.json");
  const io::LoadedTrainingSet loaded = io::LoadTrainingSet(
      io::LoadClipList(std::string(MFGP_SOURCE_DIR) + "/configs/paper-train.json"), root, config.model.std_floor);
  model::Model m = model::Train(config.model, loaded.data, mocap::FeatureNames(), config.train, {}).model;
  m.provenance = loaded.set.provenance;
  const mocap::Skeleton& skeleton = *loaded.clips.clips.front().skeleton;
  std::vector<ordered_json> rows;
  const double n = m.data.num_points(), d = m.data.num_dims();
  for (const bool transition : {false, true}) {
    for (const int frames : {1000, 10000}) {
      synth::SynthesisRequest r;
      r.styles["subject"] = {synth::StyleChoice::Kind::kLearned, "02", "", 0, 0};
      r.styles["gait"] = transition
                             ? synth::StyleChoice{synth::StyleChoice::Kind::kTransition, "walk", "run", 0, frames}
                             : synth::StyleChoice{synth::StyleChoice::Kind::kLearned, "stride", "", 0, 0};
      r.frames = frames;
      std::vector<double> synth, decode;
      for (int k = 0; k < repeats; ++k) {
        const auto t0 = Clock::now();
        synth::Synthesis s = synth::Synthesise(m, r);
        const auto t1 = Clock::now();
        const synth::GeneratedMotion g = synth::GenerateMotion(m, skeleton, std::move(s));
        synth.push_back(Seconds(t0, t1) * 1e3);
        decode.push_back(Seconds(t1, Clock::now()) * 1e3);
      }
      std::sort(synth.begin(), synth.end());
      std::sort(decode.begin(), decode.end());
      const double mrows = frames - 1.0;
      const double flops_other = 2 * n * n * d + 2 * mrows * n * d + (transition ? 2 * 64 * mrows * n : 0);
      const double floor_ms =
          1e3 * (n * n * n / 3 / (rates.chol_gflops * 1e9) + flops_other / (rates.gemm_gflops * 1e9));
      rows.push_back({{"benchmark", "synth"},
                      {"N", m.data.num_points()},
                      {"style", transition ? "walk->run" : "02 stride"},
                      {"frames", frames},
                      {"synth_ms", synth[synth.size() / 2]},
                      {"floor_ms", floor_ms},
                      {"ratio_to_floor", synth[synth.size() / 2] / floor_ms},
                      {"decode_and_checks_ms", decode[decode.size() / 2]}});
    }
  }
  return rows;
}

void PrintTable(const std::vector<ordered_json>& rows, const std::string& kind) {
  std::vector<std::string> keys;
  for (const auto& r : rows) {
    if (r["benchmark"] != kind) continue;
    for (const auto& item : r.items()) {
      if (item.key() != "benchmark" && std::find(keys.begin(), keys.end(), item.key()) == keys.end())
        keys.push_back(item.key());
    }
  }
  if (keys.empty()) return;
  std::printf("\n### %s\n\n|", kind.c_str());
  for (const auto& k : keys) std::printf(" %s |", k.c_str());
  std::printf("\n|");
  for (std::size_t i = 0; i < keys.size(); ++i) std::printf(" --- |");
  std::printf("\n");
  for (const auto& r : rows) {
    if (r["benchmark"] != kind) continue;
    std::printf("|");
    for (const auto& k : keys) {
      const auto& v = r.contains(k) ? r[k] : ordered_json();
      if (v.is_number_float()) {
        std::printf(" %.4g |", v.get<double>());
      } else if (v.is_string()) {
        std::printf(" %s |", v.get<std::string>().c_str());
      } else {
        std::printf(" %s |", v.dump().c_str());
      }
    }
    std::printf("\n");
  }
}

}  // namespace

int main(int argc, char** argv) {
#if MFGP_HAVE_MPI
  std::unique_ptr<mpi::MpiSession> session;
  std::unique_ptr<mpi::MpiCollective> collective;
  if (mpi::LaunchedByMpi()) {
    session = std::make_unique<mpi::MpiSession>(&argc, &argv);
    collective = std::make_unique<mpi::MpiCollective>();
  }
#endif
  CLI::App app{"mfgp-bench: performance figures (parse, rates, eval, sparse, train, synth, mpi)", "mfgp-bench"};
  std::string data;
  bool json = false;
  int repeats = 5, threads = 1;
  std::vector<std::string> only;
  std::vector<int> sizes = {314, 1000, 2000};
  app.add_option("--data", data, "CMU data folder (default $MFGP_DATA, else ../shared/cmu)");
  app.add_flag("--json", json, "print the figures as a JSON list");
  app.add_option("--repeats", repeats, "runs of each timing (median reported; parse: best)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--threads", threads, "threads for Eigen's dense algebra")->check(CLI::Range(1, 256));
  app.add_option("--only", only,
                 "benchmarks to run: parse rates eval sparse train synth mpi (default: all but mpi; mpi under mpirun)");
  auto* sizes_opt = app.add_option("--sizes", sizes, "N of the eval benchmark (and of mpi: default 20000 100000)");
  std::vector<int> sparse_sizes = {1000, 2000, 5000, 20000, 100000};
  std::vector<int> inducing = {100, 200, 400};
  std::vector<std::string> sparse_models = {"cdm-style", "gpdm-style"};
  app.add_option("--sparse-sizes", sparse_sizes, "N of the sparse benchmark");
  auto* inducing_opt = app.add_option("--inducing", inducing, "M of the sparse benchmark (and of mpi: default 200)");
  app.add_option("--sparse-models", sparse_models, "models of the sparse benchmark (cdm-style, gpdm-style, ...)");
  std::string approximation = "vfe";
  app.add_option("--approximation", approximation, "the sparse benchmark's approximation")
      ->check(CLI::IsMember({"vfe", "fitc", "dtc"}));
  CLI11_PARSE(app, argc, argv);
  model::Approximation sparse_type = model::Approximation::kVfe;
  model::ParseApproximation(approximation, &sparse_type);
  apps::KeepFreedMemory();
  Eigen::setNbThreads(threads);
  auto wanted = [&](const std::string& b) {
    if (b == "mpi") return std::find(only.begin(), only.end(), b) != only.end();
    return only.empty() || std::find(only.begin(), only.end(), b) != only.end();
  };
  if (wanted("mpi")) {
#if MFGP_HAVE_MPI
    if (collective == nullptr) {
      std::fprintf(stderr, "mfgp-bench: usage error: --only mpi runs under mpirun -np P\n");
      return 1;
    }
    const std::vector<int> mpi_sizes = sizes_opt->count() > 0 ? sizes : std::vector<int>{20000, 100000};
    const std::vector<int> mpi_inducing = inducing_opt->count() > 0 ? inducing : std::vector<int>{200};
    std::vector<ordered_json> rows;
    try {
      for (int n : mpi_sizes)
        for (int mm : mpi_inducing)
          for (const std::string& name : sparse_models)
            rows.push_back(RunMpi(collective.get(), n, mm, name, n >= 50000 ? std::max(3, repeats / 2) : repeats));
    } catch (const Error& e) {
      std::fprintf(stderr, "mfgp-bench [rank %d]: %s: %s\n", collective->rank(), ErrorKindName(e.kind()), e.what());
      mpi::MpiSession::Abort(2);
    }
    if (collective->root()) {
      if (json) {
        std::printf("%s\n", ordered_json(rows).dump(1).c_str());
      } else {
        PrintTable(rows, "mpi");
      }
    }
    return 0;
#else
    std::fprintf(stderr, "mfgp-bench: usage error: --only mpi needs a build with MFGP_MPI=ON\n");
    return 1;
#endif
  }
  try {
    std::vector<ordered_json> rows;
    const std::string root = (wanted("parse") || wanted("train") || wanted("synth"))
                                 ? io::ResolveDataRoot(data, std::getenv("MFGP_DATA")).path
                                 : "";
    if (wanted("parse")) rows.push_back(RunParse(root, repeats));
    const Rates rates = MeasureRates(1000);
    rows.push_back({{"benchmark", "rates"},
                    {"threads", threads},
                    {"gemm_gflops", rates.gemm_gflops},
                    {"cholesky_gflops", rates.chol_gflops}});
    if (wanted("eval")) {
      for (int n : sizes) {
        for (const char* name : {"gplvm-rbf", "product-9d", "gpdm-style", "cdm-style"}) {
          rows.push_back(RunEval(n, name, rates, n >= 2000 ? std::max(3, repeats / 2) : repeats));
        }
      }
    }
    if (wanted("sparse")) {
      for (int n : sparse_sizes) {
        for (const std::string& name : sparse_models) {
          for (int mm : inducing) {
            if (mm > n / 2) continue;
            rows.push_back(
                RunSparseEval(n, mm, name, rates, n >= 20000 ? std::max(3, repeats / 3) : repeats, sparse_type));
          }
        }
      }
    }
    if (wanted("train")) {
      for (const char* v : {"gpdm", "gpdm-style", "bgpdm", "bgpdm-style", "cdm-style"})
        rows.push_back(RunTrain(root, v));
    }
    if (wanted("synth")) {
      for (const ordered_json& r : RunSynth(root, rates, repeats)) rows.push_back(r);
    }
    if (json) {
      std::printf("%s\n", ordered_json(rows).dump(1).c_str());
    } else {
      for (const char* kind : {"parse", "rates", "eval", "sparse", "train", "synth"}) PrintTable(rows, kind);
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "mfgp-bench: %s: %s\n", ErrorKindName(e.kind()), e.what());
    return 2;
  }
  return 0;
}
