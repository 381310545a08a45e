// Run-time choice of the SIMD kernels, so one binary runs on any x86-64. NEU_ACCEL_SIMD=scalar|avx2|
// avx512 in the environment caps the level (tests use it to run every kernel the CPU supports).
#pragma once

namespace neumann::detail {

enum class SimdLevel { Scalar, Avx2, Avx512 };  // ordered: a cap keeps the lower of two

/// The level used when NEU_ACCEL_SIMD is unset: AVX2, since the AVX-512 BVH kernel measured no
/// faster than the AVX2 one on this project's machine, an AMD Zen 4 (docs/PERFORMANCE.md,
/// "AVX-512 traversal kernel"); NEU_ACCEL_SIMD=avx512 selects it.
inline constexpr SimdLevel k_default_simd_cap = SimdLevel::Avx2;

/// Best level this CPU supports, capped by NEU_ACCEL_SIMD (else k_default_simd_cap); read at each
/// build.
SimdLevel simd_level();
/// Best level this CPU supports, whatever the environment says.
SimdLevel cpu_simd_level();
const char* simd_level_name(SimdLevel level);

}  // namespace neumann::detail
