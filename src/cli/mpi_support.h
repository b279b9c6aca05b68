#pragma once
// MPI for the commands that shard their work over ranks (`mpirun -np P walkrun verify --sweep N`, `mpirun -np P
// walkrun robustness …`): only compiled with WALKRUN_WITH_MPI (src/CMakeLists.txt).
#ifdef WALKRUN_WITH_MPI
#include <string>
#include <vector>

namespace walkrun::cli {

/// True when started by mpirun/mpiexec (Open MPI or a PMI launcher): only then is MPI initialised, so a plain
/// `walkrun verify --sweep` or `walkrun robustness` never pays for (or depends on) an MPI runtime.
[[nodiscard]] bool launched_by_mpi();

/// MPI_Init … MPI_Finalize for the lifetime of the object, with this process's rank and the number of ranks.
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  [[nodiscard]] int rank() const { return rank_; }
  [[nodiscard]] int size() const { return size_; }
  /// Every rank's `mine`, gathered on rank 0 in rank order (MPI_Gatherv); empty on the other ranks.
  [[nodiscard]] std::vector<std::string> gather(const std::string& mine) const;
  /// Ends every rank with `status` (MPI_Abort): a rank that failed cannot leave the others waiting in gather().
  [[noreturn]] void abort(int status) const;

 private:
  int rank_ = 0, size_ = 1;
};

}  // namespace walkrun::cli
#endif
