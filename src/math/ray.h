// A ray with its valid parameter interval [tmin, tmax].
#pragma once
#include "math/vec.h"

namespace neumann {

struct Ray {
    Vec3f o;
    Vec3f d;  // not necessarily unit length; t is measured in units of |d|
    float tmin = 0;
    float tmax = infinity;
    Vec3f at(float t) const { return o + d * t; }
};

}  // namespace neumann
