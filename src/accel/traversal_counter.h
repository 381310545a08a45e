// The counter of the traversal kernels. Each kernel is a template over a pack of counters,
// `const Counter&... count`, and counts with fold expressions such as `(count.node(), ...)`: the
// plain kernels are instantiated with an empty pack, which leaves their signature and body those
// of a kernel that never counted (nothing to optimise away), and only Accel::intersect_counted
// and occluded_counted run the instantiation with one Counts.
#pragma once
#include "accel/accel.h"
#include "accel/tri_block.h"

namespace neumann::detail {

struct Counts {
    TraversalCounts& c;
    void node() const { ++c.nodes; }
    void boxes(uint32_t n) const { c.boxes += n; }
    /// One block tested: all of its used lanes count, whatever lane hits first.
    void block(const TriBlock8& b) const {
        uint32_t n = 0;
        while (n < uint32_t(k_block_width) && b.prim[n] != invalid_prim) ++n;
        c.triangles += n;
    }
    void triangles(uint64_t n) const { c.triangles += n; }
    void cell() const { ++c.cells; }
};

}  // namespace neumann::detail
