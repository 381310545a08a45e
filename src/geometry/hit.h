// What a ray query returns: the smallest record from which everything else is computed once.
#pragma once
#include <cstdint>
#include "math/constants.h"

namespace neumann {

inline constexpr uint32_t invalid_prim = 0xFFFFFFFFu;

struct Hit {
    float t = infinity;
    uint32_t prim = invalid_prim;  // triangle index in the accelerator's input order
    float u = 0, v = 0;            // barycentrics of v1 and v2 (v0 has 1 - u - v)
    uint32_t instance = invalid_prim;  // two-level structures: the instance hit (prim is then its prototype's)
    bool valid() const { return prim != invalid_prim; }
};

}  // namespace neumann
