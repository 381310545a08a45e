#include "distributed/mpi_process_group.h"

// MPI's C interface only: OpenMPI's and MPICH's mpi.h otherwise pull in their C++ bindings,
// which live in another library.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>

namespace neumann {

namespace {
// MPI counts are ints: long buffers go in pieces of at most 2^30 elements.
constexpr size_t piece = size_t(1) << 30;
}  // namespace

MpiProcessGroup::MpiProcessGroup(int& argc, char**& argv) {
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    // A test hook only (tests/app/mpi_render_test.cpp): a rank that dies in the middle of a render.
    if (const char* r = std::getenv("NEU_TEST_MPI_ABORT_RANK")) abort_rank_ = std::atoi(r);
}

MpiProcessGroup::~MpiProcessGroup() { MPI_Finalize(); }

int MpiProcessGroup::broadcast(int value) const {
    MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
    return value;
}

std::vector<std::string> MpiProcessGroup::gather(const std::string& bytes) const {
    if (rank_ == abort_rank_ && gathers_++ == 0) {
        std::fprintf(stderr, "neumann: rank %d: NEU_TEST_MPI_ABORT_RANK, dying\n", rank_);
        std::abort();
    }
    // Rank by rank to rank 0: a length, then the bytes in pieces (no 2 GiB limit of MPI_Gatherv).
    std::vector<std::string> parts;
    if (rank_ != 0) {
        uint64_t n = bytes.size();
        MPI_Send(&n, 1, MPI_UINT64_T, 0, 1, MPI_COMM_WORLD);
        for (size_t at = 0; at < bytes.size(); at += piece)
            MPI_Send(bytes.data() + at, int(std::min(piece, bytes.size() - at)), MPI_BYTE, 0, 2, MPI_COMM_WORLD);
        return parts;
    }
    parts.resize(size_t(size_));
    parts[0] = bytes;
    for (int from = 1; from < size_; ++from) {
        uint64_t n = 0;
        MPI_Recv(&n, 1, MPI_UINT64_T, from, 1, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        std::string& p = parts[size_t(from)];
        p.resize(size_t(n));
        for (size_t at = 0; at < p.size(); at += piece)
            MPI_Recv(p.data() + at, int(std::min(piece, p.size() - at)), MPI_BYTE, from, 2, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    }
    return parts;
}

bool MpiProcessGroup::any(bool flag) const {
    int v = flag ? 1 : 0, out = 0;
    MPI_Allreduce(&v, &out, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD);
    return out != 0;
}

double MpiProcessGroup::max(double value) const {
    double out = 0;
    MPI_Allreduce(&value, &out, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    return out;
}

namespace {
template <class T>
void reduce_sum(T* values, size_t count, MPI_Datatype type, int rank) {
    for (size_t at = 0; at < count; at += piece) {
        const int n = int(std::min(piece, count - at));
        if (rank == 0) MPI_Reduce(MPI_IN_PLACE, values + at, n, type, MPI_SUM, 0, MPI_COMM_WORLD);
        else MPI_Reduce(values + at, nullptr, n, type, MPI_SUM, 0, MPI_COMM_WORLD);
    }
}
}  // namespace

void MpiProcessGroup::sum_to_root(uint64_t* values, size_t count) const { reduce_sum(values, count, MPI_UINT64_T, rank_); }
void MpiProcessGroup::sum_to_root(int64_t* values, size_t count) const { reduce_sum(values, count, MPI_INT64_T, rank_); }

void MpiProcessGroup::abort(int code) const {
    MPI_Abort(MPI_COMM_WORLD, code);
    std::_Exit(code);
}

}  // namespace neumann
