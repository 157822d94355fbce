// mfgp-predict: prediction with a trained model. Needs mfgp-train's models, which are not in this
// build; the program has no commands yet and says so.
#include <iostream>

#include "cli_common.h"

int main(int argc, char** argv) {
  using namespace mfgp;
  CLI::App app{"mfgp-predict: prediction from a trained model (not in this build yet: there are "
               "no models to predict with)", "mfgp-predict"};
  apps::CommonOptions common;
  apps::AddCommonOptions(&app, &common);
  return apps::RunMain(&app, argc, argv, common, [&] {
    std::cerr << "mfgp-predict: usage error: this build has no prediction commands yet (models "
                 "come with mfgp-train's training); see --help\n";
    return apps::kExitUsage;
  });
}
