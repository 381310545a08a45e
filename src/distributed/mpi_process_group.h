// ProcessGroup over MPI_COMM_WORLD, for `mpirun -np N neumann render ...` (docs/distributed.md).
// Built only when CMake finds MPI (NEU_HAVE_MPI); the render drivers know only ProcessGroup.
#pragma once
#include "core/process_group.h"

namespace neumann {

class MpiProcessGroup final : public ProcessGroup {
  public:
    /// MPI_Init; every collective is called from the thread that constructed the group.
    MpiProcessGroup(int& argc, char**& argv);
    /// MPI_Finalize.
    ~MpiProcessGroup() override;
    MpiProcessGroup(const MpiProcessGroup&) = delete;
    MpiProcessGroup& operator=(const MpiProcessGroup&) = delete;

    int rank() const override { return rank_; }
    int size() const override { return size_; }
    int broadcast(int value) const override;
    std::vector<std::string> gather(const std::string& bytes) const override;
    bool any(bool flag) const override;
    double max(double value) const override;
    void sum_to_root(uint64_t* values, size_t count) const override;
    void sum_to_root(int64_t* values, size_t count) const override;

    /// Ends every process of the group with this exit code (MPI_Abort): for a rank that fails
    /// while the others wait for it in a collective.
    [[noreturn]] void abort(int code) const;

  private:
    int rank_ = 0, size_ = 1;
    int abort_rank_ = -1;           // NEU_TEST_MPI_ABORT_RANK: that rank dies at its first gather
    mutable int gathers_ = 0;
};

}  // namespace neumann
