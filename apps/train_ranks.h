// mfgp-train over several processes: the ranks an MPI launcher started this process among
// (model/shared_training.h), or none. Without MFGP_MPI, or when not started by a launcher, there are
// none and mfgp-train runs as one process.
#pragma once

#include <memory>
#include <string>

#include "core/collective.h"

namespace mfgp::apps {

class Ranks {
 public:
  // Initialises MPI when this process was started by an MPI launcher (and the build has MPI).
  Ranks(int* argc, char*** argv);
  ~Ranks();
  Ranks(const Ranks&) = delete;
  Ranks& operator=(const Ranks&) = delete;
  // Null when there is one process.
  Collective* collective() const { return collective_.get(); }
  bool root() const { return collective_ == nullptr || collective_->root(); }
  // "" for one process, else " [rank r/P]" for messages.
  std::string Tag() const;
  // Ends every rank at once with this exit code (after this rank's message is out); returns the
  // code when there is one process.
  int Fail(int exit_code) const;

 private:
  struct Session;
  std::unique_ptr<Session> session_;
  std::unique_ptr<Collective> collective_;
};

}  // namespace mfgp::apps
