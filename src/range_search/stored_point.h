// The record both search structures keep per point: its position beside the caller's index, so a
// query reads one contiguous 16-byte record per candidate and never the caller's array.
#pragma once
#include <cstdint>
#include <type_traits>
#include "math/vec.h"

namespace neumann {

/// A point as stored by HashGrid and PointKdTree: a copy of its position and its index in the
/// caller's array (what a query reports).
struct StoredPoint {
    Vec3f position;
    uint32_t index;
};
static_assert(sizeof(StoredPoint) == 16, "one aligned 16-byte record per point");

/// Calls visit(index) or visit(index, squared_distance), whichever the visitor accepts.
template <class F> inline void report_point(F& visit, uint32_t index, float squared_distance) {
    if constexpr (std::is_invocable_v<F&, uint32_t, float>) visit(index, squared_distance);
    else visit(index);
}

}  // namespace neumann
