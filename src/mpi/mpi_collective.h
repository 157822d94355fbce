// mfgp's Collective (core/collective.h) over MPI_COMM_WORLD (Open MPI; CMake option MFGP_MPI), and
// the MPI session of a program. Only built with MFGP_MPI=ON.
#pragma once

#include <memory>

#include "core/collective.h"

namespace mfgp::mpi {

// True when an MPI launcher (mpirun, mpiexec, srun with PMI/PMIx) started this process: only then
// does a program initialise MPI, so that it runs as before when started on its own.
bool LaunchedByMpi();

class MpiCollective : public Collective {
 public:
  // MPI must be initialised (MpiSession).
  MpiCollective();
  int rank() const override { return rank_; }
  int ranks() const override { return ranks_; }
  // Reduced to the root, then broadcast: every rank gets the root's bits (MPI_Allreduce does not
  // promise the same bits on every rank, and the ranks must take the same numerical decisions).
  void SumAll(double* values, std::size_t n) override;
  void SumToRoot(double* values, std::size_t n) override;
  void MaxAll(double* values, std::size_t n) override;
  void Broadcast(double* values, std::size_t n) override;
  // MPI_Gather of the sizes, then MPI_Gatherv (at most INT_MAX bytes from a rank and in all).
  std::vector<std::string> GatherToRoot(const std::string& mine) override;
  double bytes() const override { return bytes_; }

 private:
  int rank_ = 0, ranks_ = 1;
  double bytes_ = 0;
};

// MPI_Init on construction, MPI_Finalize on destruction. Abort ends every rank of the job at once
// with the exit code (a rank that fails alone must not leave the others waiting).
class MpiSession {
 public:
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  [[noreturn]] static void Abort(int exit_code);
};

}  // namespace mfgp::mpi
