#include "train_ranks.h"

#include <cstdio>
#include <iostream>

#if MFGP_HAVE_MPI
#include "mpi/mpi_collective.h"
#endif

namespace mfgp::apps {

#if MFGP_HAVE_MPI
struct Ranks::Session {
  Session(int* argc, char*** argv) : mpi(argc, argv) {}
  mpi::MpiSession mpi;
};
Ranks::Ranks(int* argc, char*** argv) {
  if (!mpi::LaunchedByMpi()) return;
  session_ = std::make_unique<Session>(argc, argv);
  auto collective = std::make_unique<mpi::MpiCollective>();
  if (collective->ranks() > 1) collective_ = std::move(collective);
}
#else
struct Ranks::Session {};
Ranks::Ranks(int*, char***) {}
#endif

Ranks::~Ranks() = default;

std::string Ranks::Tag() const {
  if (collective_ == nullptr) return "";
  return " [rank " + std::to_string(collective_->rank()) + "/" + std::to_string(collective_->ranks()) + "]";
}

int Ranks::Fail(int exit_code) const {
#if MFGP_HAVE_MPI
  if (collective_ != nullptr && exit_code != 0 && exit_code != 130) {  // 130: interrupted, every rank stops
    std::cerr.flush();
    std::fflush(stderr);
    mpi::MpiSession::Abort(exit_code);
  }
#endif
  return exit_code;
}

}  // namespace mfgp::apps
