// mfgp-train: learns a multifactor GP model from a clip list. This build loads and checks the
// training clips (every listed clip must exist and parse, and featurise) and prints what a model
// would be trained on; the model itself comes with the next release.
#include <spdlog/spdlog.h>

#include <iostream>

#include "cli_common.h"
#include "io/clip_list.h"
#include "mocap/features.h"

int main(int argc, char** argv) {
  using namespace mfgp;
  CLI::App app{"mfgp-train: check a training clip list (model training is not in this build yet)",
               "mfgp-train"};
  apps::CommonOptions common;
  apps::AddCommonOptions(&app, &common);
  std::string clips, data;
  app.add_option("--clips", clips, "training clip list (JSON)")->required()->check(CLI::ExistingFile);
  apps::AddDataOption(&app, &data);

  return apps::RunMain(&app, argc, argv, common, [&] {
    const io::ClipList list = io::LoadClipList(clips);
    const io::LoadedClips loaded = io::LoadClips(list, apps::DataRootFrom(data), io::MissingClips::kError);
    std::cout << "| clip | subject | gait | frames | feature rows | source frames |\n"
              << "| --- | --- | --- | ---: | ---: | --- |\n";
    long total = 0;
    for (const io::LoadedClip& c : loaded.clips) {
      const long rows = mocap::EncodeFeatures(*c.skeleton, c.motion).features.rows();
      total += rows;
      std::cout << "| " << c.spec.DisplayName() << " | " << c.spec.Label("subject") << " | "
                << c.spec.Label("gait") << " | " << c.motion.num_frames() << " | " << rows << " | "
                << c.motion.SourceFrame(0) << "-" << c.motion.SourceFrame(c.motion.num_frames() - 1)
                << " |\n";
    }
    std::cout << "\n" << loaded.clips.size() << " clips, " << total
              << " training frames (89-D features, downsampled by " << list.downsample << ").\n";
    spdlog::warn("model training is not implemented in this build; the clips above are what it will use");
    return apps::kExitOk;
  });
}
