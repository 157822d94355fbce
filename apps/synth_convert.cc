// mfgp-synth convert and features: a CMU clip to BVH or AMC (directly or through the 89-D features),
// and the 89-D features of a clip list as CSV.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>

#include "analysis/motion_checks.h"
#include "cli_common.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/text.h"
#include "io/clip_list.h"
#include "io/csv.h"
#include "io/data_root.h"
#include "mocap/amc.h"
#include "mocap/bvh.h"
#include "mocap/features.h"
#include "mocap/rotation.h"
#include "synth/foot_lock.h"
#include "synth/report.h"
#include "synth_commands.h"

namespace mfgp::apps {

namespace {

struct ConvertOptions {
  std::string asf, amc, output, report, data, order = "ZYX", units = "metres";
  bool via_features = false, foot_lock = false;
  int downsample = 1;
};

int Convert(const ConvertOptions& o) {
  const std::string root = DataRootFor({o.asf, o.amc}, o.data);
  const std::string asf = io::ResolveInputPath(o.asf, root);
  const std::string amc = io::ResolveInputPath(o.amc, root);
  const mocap::Skeleton skeleton = mocap::LoadSkeleton(asf);
  mocap::Motion motion = mocap::Downsample(mocap::LoadMotion(amc, skeleton), o.downsample);
  if (o.via_features) {
    const mocap::EncodedClip encoded = mocap::EncodeFeatures(skeleton, motion);
    const long first = motion.first_frame_number;
    const int step = motion.frame_step;
    motion = mocap::DecodeFeatures(skeleton, encoded.features, encoded.start, motion.frame_time);
    motion.first_frame_number = first;
    motion.frame_step = step;
    spdlog::info("through the 89-D features: {} feature rows", encoded.features.rows());
  }
  if (o.foot_lock) {
    const analysis::MotionReport before = analysis::CheckMotion(skeleton, motion);
    const synth::FootLockReport r = synth::FootLock(skeleton, &motion);
    const analysis::MotionReport after = analysis::CheckMotion(skeleton, motion);
    spdlog::info(
        "foot lock: {} contacts, {} frames solved; skate {:.3f} -> {:.3f} m/s, every foot {:.3f} -> {:.3f} m/s; "
        "largest "
        "change hip {:.1f}, knee {:.1f}, ankle {:.1f} degrees (95th percentile hip/knee {:.1f}); root lowered {:.3f} "
        "m; "
        "{} targets out of reach, ankles at most {:.3f} m from their targets",
        r.contacts, r.frames_changed, before.skate.mean_speed, after.skate.mean_speed, before.every_foot.mean_speed,
        after.every_foot.mean_speed, r.max_hip_change_deg, r.max_knee_change_deg, r.max_ankle_change_deg,
        r.p95_hip_knee_change_deg, r.max_root_drop, r.unreachable, r.max_target_miss);
  }
  // The motion and its report are staged and renamed together.
  AtomicOutputs outputs;
  const std::string ext = mfgp::ToLower(std::filesystem::path(o.output).extension().string());
  if (ext == ".amc") {
    outputs.Add(o.output, mocap::FormatAmc(skeleton, motion));
  } else {
    mocap::BvhOptions bvh;
    mocap::ParseAxisOrder(o.order, &bvh.rotation_order);
    bvh.metres = o.units == "metres";
    outputs.Add(o.output, mocap::FormatBvh(skeleton, motion, bvh));
  }
  if (!o.report.empty()) outputs.Add(o.report, synth::CapturedReportJson(skeleton, motion).dump(2) + "\n");
  outputs.Commit();
  spdlog::info("wrote {} ({} frames at {:.4g} Hz, {} bones)", o.output, motion.num_frames(), 1.0 / motion.frame_time,
               skeleton.num_bones());
  return kExitOk;
}

int Features(const std::string& clips_path, const std::string& output, const std::string& data) {
  const io::ClipList list = io::LoadClipList(clips_path);
  const io::LoadedClips loaded = io::LoadClips(list, DataRootFrom(data), io::MissingClips::kSkip);
  for (const io::ClipSpec& m : loaded.missing) {
    spdlog::warn("clip {} ({}) is not in the data folder: skipped", m.DisplayName(), m.amc);
  }
  if (loaded.clips.empty()) throw Error(ErrorKind::kConfig, clips_path, "none of the listed clips exists");
  std::vector<io::FeatureBlock> blocks;
  for (const io::LoadedClip& clip : loaded.clips) {
    io::FeatureBlock b;
    b.clip = clip.spec.DisplayName();
    b.values = mocap::EncodeFeatures(*clip.skeleton, clip.motion).features;
    for (int r = 0; r < b.values.rows(); ++r) {
      b.frames.push_back(clip.spec.first + r + 1);
      b.source_frames.push_back(clip.motion.SourceFrame(r + 1));
    }
    spdlog::info("{}: {} frames -> {} feature rows", b.clip, clip.motion.num_frames(), b.values.rows());
    blocks.push_back(std::move(b));
  }
  WriteFileAtomically(output, io::FormatFeatureCsv(mocap::FeatureNames(), blocks));
  spdlog::info("wrote {} ({} clips, {} missing)", output, blocks.size(), loaded.missing.size());
  return kExitOk;
}

}  // namespace

std::vector<Subcommand> AddConvert(CLI::App* app) {
  auto conv = std::make_shared<ConvertOptions>();
  CLI::App* convert = app->add_subcommand("convert", "A CMU clip to BVH (or AMC, by the output's extension)");
  convert->add_option("--asf", conv->asf, "skeleton (.asf); a path, or relative to the data folder")->required();
  convert->add_option("--amc", conv->amc, "motion (.amc); a path, or relative to the data folder")->required();
  convert->add_option("-o,--output", conv->output, "output .bvh or .amc (written atomically)")->required();
  convert->add_option("--report", conv->report,
                      "also write the clip's checks as JSON: skate, cycle frequency, speed, stride length and how "
                      "the feet land at its detected contacts (docs/synthesis.md)");
  convert->add_flag("--via-features", conv->via_features, "encode to the 89-D features and decode back before writing");
  convert->add_flag("--foot-lock", conv->foot_lock,
                    "clean foot contacts (pin each contact's foot, legs by two-bone IK) and log what changed");
  convert->add_option("--downsample", conv->downsample, "keep every N-th frame (the paper uses 4)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  convert->add_option("--rotation-order", conv->order, "BVH rotation channel order")
      ->check(CLI::IsMember({"ZYX", "ZXY", "YXZ", "YZX", "XYZ", "XZY"}))
      ->capture_default_str();
  convert->add_option("--units", conv->units, "BVH lengths: metres, or the ASF file's own units")
      ->check(CLI::IsMember({"metres", "asf"}))
      ->capture_default_str();
  AddDataOption(convert, &conv->data);

  struct FeatureOptions {
    std::string clips, output, data;
  };
  auto ft = std::make_shared<FeatureOptions>();
  CLI::App* features = app->add_subcommand("features", "The 89-D features of a clip list as CSV");
  features->add_option("--clips", ft->clips, "clip list (JSON)")->required()->check(CLI::ExistingFile);
  features->add_option("-o,--output", ft->output, "output CSV (written atomically)")->required();
  AddDataOption(features, &ft->data);

  return {{convert, [conv] { return Convert(*conv); }},
          {features, [ft] { return Features(ft->clips, ft->output, ft->data); }}};
}

}  // namespace mfgp::apps
