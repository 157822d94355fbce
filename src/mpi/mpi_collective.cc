#include "mpi/mpi_collective.h"

#include <mpi.h>

#include <climits>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/error.h"

namespace mfgp::mpi {
namespace {

void Check(int status, const char* call) {
  if (status == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(status, text, &length);
  throw Error(ErrorKind::kInternal, call, std::string(text, static_cast<std::size_t>(length)));
}

int Count(std::size_t n) {
  if (n > static_cast<std::size_t>(INT_MAX))
    throw Error(ErrorKind::kInternal, "MpiCollective", std::to_string(n) + " values in one collective");
  return static_cast<int>(n);
}

}  // namespace

bool LaunchedByMpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

MpiCollective::MpiCollective() {
  Check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
  Check(MPI_Comm_size(MPI_COMM_WORLD, &ranks_), "MPI_Comm_size");
}

void MpiCollective::SumAll(double* values, std::size_t n) {
  SumToRoot(values, n);
  Broadcast(values, n);
}

void MpiCollective::SumToRoot(double* values, std::size_t n) {
  const int count = Count(n);
  if (rank_ == 0) {
    Check(MPI_Reduce(MPI_IN_PLACE, values, count, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD), "MPI_Reduce");
  } else {
    Check(MPI_Reduce(values, nullptr, count, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD), "MPI_Reduce");
  }
  bytes_ += 8.0 * static_cast<double>(n);  // this rank's contribution to (or share of) the reduction
}

void MpiCollective::MaxAll(double* values, std::size_t n) {
  Check(MPI_Allreduce(MPI_IN_PLACE, values, Count(n), MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD), "MPI_Allreduce");
  bytes_ += 8.0 * static_cast<double>(n);
}

void MpiCollective::Broadcast(double* values, std::size_t n) {
  Check(MPI_Bcast(values, Count(n), MPI_DOUBLE, 0, MPI_COMM_WORLD), "MPI_Bcast");
  bytes_ += 8.0 * static_cast<double>(n);
}

std::vector<std::string> MpiCollective::GatherToRoot(const std::string& mine) {
  const int size = Count(mine.size());
  std::vector<int> sizes(rank_ == 0 ? static_cast<std::size_t>(ranks_) : 0);
  Check(MPI_Gather(&size, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Gather");
  std::vector<int> offsets(sizes.size(), 0);
  std::size_t total = 0;
  for (std::size_t r = 0; r < sizes.size(); ++r) {
    offsets[r] = Count(total);
    total += static_cast<std::size_t>(sizes[r]);
  }
  std::string all(Count(total), '\0');
  Check(MPI_Gatherv(mine.data(), size, MPI_CHAR, all.data(), sizes.data(), offsets.data(), MPI_CHAR, 0, MPI_COMM_WORLD),
        "MPI_Gatherv");
  bytes_ += static_cast<double>(rank_ == 0 ? total : mine.size());
  std::vector<std::string> out;
  for (std::size_t r = 0; r < sizes.size(); ++r)
    out.push_back(all.substr(static_cast<std::size_t>(offsets[r]), static_cast<std::size_t>(sizes[r])));
  return out;
}

MpiSession::MpiSession(int* argc, char*** argv) {
  int provided = 0;
  // The ranks call MPI from their main thread only (restarts run one at a time under MPI).
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
}

MpiSession::~MpiSession() { MPI_Finalize(); }

void MpiSession::Abort(int exit_code) {
  MPI_Abort(MPI_COMM_WORLD, exit_code);
  std::_Exit(exit_code);
}

}  // namespace mfgp::mpi
