// Run-time choice of the SIMD kernels, so one binary runs on any x86-64. NEU_ACCEL_SIMD=scalar|avx2
// in the environment caps the level (tests use it to exercise the fallback).
#pragma once

namespace neumann::detail {

enum class SimdLevel { Scalar, Avx2 };

/// Best level this CPU supports, capped by NEU_ACCEL_SIMD; read at each build.
SimdLevel simd_level();
const char* simd_level_name(SimdLevel level);

}  // namespace neumann::detail
