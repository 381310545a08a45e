// The processes that render one image together (`mpirun -np N neumann render ...`): each knows its
// rank among them, and the render drivers exchange their work through these few collective
// operations. Every process of the group must make the same calls in the same order. The library
// knows only this interface; src/distributed/ implements it with MPI, and without a group (nullptr
// or a group of one) the drivers render exactly as a single process does. docs/distributed.md.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace neumann {

class ProcessGroup {
  public:
    virtual ~ProcessGroup() = default;
    /// This process's number, 0 (the one that reduces and writes) to size() - 1.
    virtual int rank() const = 0;
    virtual int size() const = 0;

    /// Rank 0's value, on every rank.
    virtual int broadcast(int value) const = 0;
    /// Every rank's bytes, by rank, on rank 0; empty on the others.
    virtual std::vector<std::string> gather(const std::string& bytes) const = 0;
    /// True on every rank when the flag is true on any.
    virtual bool any(bool flag) const = 0;
    /// The largest of every rank's value, on every rank.
    virtual double max(double value) const = 0;
    /// On rank 0, values[i] becomes the sum of every rank's values[i]; the others keep theirs.
    virtual void sum_to_root(uint64_t* values, size_t count) const = 0;
    virtual void sum_to_root(int64_t* values, size_t count) const = 0;
};

/// More than one process renders: the drivers split the work.
inline bool distributed(const ProcessGroup* g) { return g && g->size() > 1; }
/// True when the flag is set on any process of the group (the flag itself without one).
inline bool any_rank(const ProcessGroup* g, bool flag) { return distributed(g) ? g->any(flag) : flag; }
/// This process writes the results (the only one, or rank 0).
inline bool writes_results(const ProcessGroup* g) { return !g || g->rank() == 0; }

}  // namespace neumann
