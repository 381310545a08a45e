// The oracle: every usable triangle is tested against every ray with the scalar watertight test.
#pragma once
#include <memory>
#include "accel/accel.h"

namespace neumann::detail {

std::unique_ptr<Accel> build_brute_force(const TriangleInput& input, const AccelOptions& options);

}  // namespace neumann::detail
