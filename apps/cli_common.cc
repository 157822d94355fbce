#include "cli_common.h"

#include <malloc.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "core/error.h"
#include "io/data_root.h"
#include "io/model_json.h"

namespace mfgp::apps {

void AddCommonOptions(CLI::App* app, CommonOptions* options) {
  app->add_option("--log-level", options->log_level, "trace, debug, info, warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
  app->set_version_flag("--version", std::string("mfgp ") + MFGP_VERSION);
  app->fallthrough();  // --log-level may also follow a subcommand
}

void AddDataOption(CLI::App* app, std::string* data) {
  app->add_option("--data", *data,
                  "CMU data folder (SS/SS.asf, SS/SS_TT.amc); default $MFGP_DATA, else "
                  "../shared/cmu beside the checkout");
}

std::string DataRootFrom(const std::string& data_option) {
  const io::DataRoot root = io::ResolveDataRoot(data_option, std::getenv("MFGP_DATA"));
  spdlog::debug("data root {} (from {})", root.path, root.origin);
  return root.path;
}

const CLI::Validator kFinite(
    [](std::string& text) {
      double v = 0;
      std::size_t used = 0;
      try {
        v = std::stod(text, &used);
      } catch (const std::exception&) {
        return std::string("expected a number, got '") + text + "'";
      }
      if (used != text.size() || !std::isfinite(v)) return std::string("must be a finite number, got '") + text + "'";
      return std::string();
    },
    "FINITE");

std::string DataRootFor(const std::vector<std::string>& paths, const std::string& data_option) {
  bool as_given = data_option.empty();
  for (const std::string& p : paths) as_given = as_given && std::filesystem::exists(p);
  return as_given ? std::string() : DataRootFrom(data_option);
}

namespace {
// One error line in one write: under mpirun every rank's stderr is forwarded (and mpirun's own
// MPI_ABORT banner lands between writes), so a line written piece by piece can arrive split.
void PrintErrorLine(const std::string& line) { std::cerr << line << std::flush; }

int ExitCodeFor(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::kUsage:
      return kExitUsage;
    case ErrorKind::kParse:
    case ErrorKind::kConfig:
    case ErrorKind::kModel:
      return kExitBadInput;
    case ErrorKind::kNumeric:
      return kExitNumeric;
    case ErrorKind::kIo:
      return kExitIo;
    case ErrorKind::kInternal:
      return kExitInternal;
  }
  return kExitBadInput;
}
}  // namespace

void KeepFreedMemory() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}

int RunMain(CLI::App* app, int argc, char** argv, const CommonOptions& options, const std::function<int()>& body) {
  KeepFreedMemory();
  const std::string program = app->get_name();
  auto logger = spdlog::stderr_color_mt(program);
  logger->set_pattern("%n: %^%l%$: %v");
  spdlog::set_default_logger(logger);
  try {
    app->parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app->exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app->exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app->exit(e);
  } catch (const CLI::ParseError& e) {
    // One line, like every other error (a long value is shortened).
    PrintErrorLine(program + ": usage error: " + Printable(e.what(), 300) + " (see " + program + " --help)\n");
    return kExitUsage;
  }
  spdlog::set_level(spdlog::level::from_str(options.log_level));
  try {
    return body();
  } catch (const Error& e) {
    PrintErrorLine(program + ": " + ErrorKindName(e.kind()) + ": " + e.what() + "\n");
    return ExitCodeFor(e.kind());
  } catch (const std::bad_alloc&) {
    PrintErrorLine(program + ": out of memory\n");
    return kExitNumeric;
  } catch (const std::exception& e) {
    PrintErrorLine(program + ": internal error: " + e.what() + "\n");
    return kExitBadInput;
  }
}

model::Model LoadOneModel(const std::string& path) {
  model::Ensemble e = io::LoadEnsemble(path);
  if (e.size() > 1) {
    spdlog::info("{} holds an ensemble of {} fits: using the first, the lowest objective ({:.6g})", path, e.size(),
                 e.best().summary.final_objective);
  }
  return std::move(e.members.front());
}

}  // namespace mfgp::apps
