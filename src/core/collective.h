// The collective operations a computation shared by several processes needs: the library's
// interface to them, so that model/ can share an objective over ranks without depending on MPI.
// src/mpi/ implements it with MPI; a null Collective* everywhere means "one process, all the data".
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace mfgp {

class Collective {
 public:
  virtual ~Collective() = default;
  virtual int rank() const = 0;
  virtual int ranks() const = 0;
  bool root() const { return rank() == 0; }
  // Every rank's `n` values summed elementwise; the sum on every rank. All ranks call it together.
  virtual void SumAll(double* values, std::size_t n) = 0;
  // Every rank's `n` values summed elementwise, the sum on the root only (the others' values are
  // left unspecified). All ranks call it together.
  virtual void SumToRoot(double* values, std::size_t n) = 0;
  // Every rank's `n` values, the elementwise maximum on every rank (exact: the same bits on every
  // rank). All ranks call it together.
  virtual void MaxAll(double* values, std::size_t n) = 0;
  // The root's `n` values copied to every rank. All ranks call it together.
  virtual void Broadcast(double* values, std::size_t n) = 0;
  // Every rank's bytes, on the root in rank order (the others get an empty list). All ranks call
  // it together.
  virtual std::vector<std::string> GatherToRoot(const std::string& mine) = 0;
  // Bytes this process sent and received in collectives so far (for the benchmarks).
  virtual double bytes() const = 0;
};

}  // namespace mfgp
