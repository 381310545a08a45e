// Two-level acceleration: a top-level BVH over instances, each a prototype mesh built once in its
// own object space plus an affine object-to-world transform. A ray reaching an instance leaf is
// mapped into object space (direction not renormalised, so t is the same number in both spaces)
// and the prototype's structure is traversed with the closest t so far as its tmax. Memory grows
// with the number of prototypes' triangles plus one small record per instance.
#pragma once
#include <memory>
#include <span>
#include <vector>
#include "accel/accel.h"
#include "math/transform.h"

namespace neumann {

/// One placement of a prototype: Hit::instance is the index of this record in the build input.
struct InstanceInput {
    uint32_t prototype = 0;  // index into the prototypes handed to build_instance_bvh
    Transform object_to_world;
};

/// Builds the top level over `instances`; `prototypes` are built structures in object space (one
/// per mesh, any kind but normally AccelKind::Bvh) that the result takes over. Hits report
/// Hit::prim as the prototype's triangle index and Hit::instance as the instance index. Instances
/// of empty prototypes and with non-finite or singular transforms are left out.
std::unique_ptr<Accel> build_instance_bvh(std::vector<std::unique_ptr<Accel>> prototypes,
                                          std::span<const InstanceInput> instances, const AccelOptions& options = {});

/// Embree's own instancing over the same input, the yardstick of neumann-bench-instances (one
/// Embree scene per prototype committed once, RTC_GEOMETRY_TYPE_INSTANCE per placement); null when
/// Embree is not built in. Not used by the renderer.
std::unique_ptr<Accel> build_embree_instances(std::span<const TriangleInput> prototypes,
                                              std::span<const InstanceInput> instances);

/// The world-space box of an object-space box under an affine transform (its eight corners).
Bounds3f transform_bounds(const Transform& xf, const Bounds3f& b);

}  // namespace neumann
