// mfgp-synth: motions out of mfgp. `generate` (a new motion from a trained model [WFH07 sec. 4.2]
// as BVH / AMC, with its checks and a contact sheet), `sheet` (contact sheet of a real clip),
// `latent` (picture of a model's latent space), `grid` (every subject x gait pair, [WFH07] Figure
// 2), `convert` (a CMU clip to BVH or AMC, directly or through the 89-D features), `features`
// (the 89-D features of a clip list as CSV) and `view` (BVH motions as an HTML page that plays
// them). Each subcommand lives in its synth_*.cc file.
#include "cli_common.h"
#include "synth_commands.h"

int main(int argc, char** argv) {
  using namespace mfgp;
  CLI::App app{
      "mfgp-synth: motions out of mfgp (new motions, contact sheets, latent plots, BVH and AMC export, 89-D features, "
      "an HTML viewer)",
      "mfgp-synth"};
  apps::CommonOptions common;
  apps::AddCommonOptions(&app, &common);
  app.require_subcommand(1);
  std::vector<apps::Subcommand> commands = {apps::AddGenerate(&app), apps::AddView(&app)};
  for (auto* add : {&apps::AddPictures, &apps::AddConvert}) {
    for (apps::Subcommand& s : add(&app)) commands.push_back(std::move(s));
  }
  return apps::RunMain(&app, argc, argv, common, [&] {
    for (const apps::Subcommand& s : commands) {
      if (s.command->parsed()) return s.run();
    }
    return apps::kExitUsage;  // not reached: require_subcommand(1)
  });
}
