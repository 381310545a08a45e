// The Utah teapot: Newell's 32 bicubic Bezier patches (306 control points, 1975; the bottom
// patches added later in the common data set), tessellated uniformly per patch.
#pragma once
#include "geometry/mesh.h"

namespace neumann {

/// Tessellates each of the 32 patches into a subdivisions x subdivisions grid of quads (two
/// triangles each), (subdivisions + 1)^2 vertices per patch (patch edges are not welded; the
/// classic teapot is not closed anyway). No triangle has zero area: the cells at the lid's and
/// bottom's poles, where a patch edge collapses to a point, are one triangle, so there are
/// 32 * subdivisions^2 * 2 - 8 * subdivisions triangles (4 fewer at subdivision 1, where the
/// spout opening's cells are flat). Y is up: about x in [-3, 3.434] (handle to spout),
/// y in [0, 3.15], z in [-2, 2]. Normals are unit and outward, from the patch derivatives (the
/// poles use the limit normal); uvs are the patch parameters in [0, 1]^2.
TriangleMesh make_utah_teapot(int subdivisions);

/// The surface point of patch (0..31) at parameters (u, v) in [0, 1]^2, y up.
Vec3f utah_teapot_point(int patch, float u, float v);

}  // namespace neumann
