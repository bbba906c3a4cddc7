// The start-up check of a build for an x86-64 level (CMake option ACUAV_ARCH, CMakeLists.txt).
// This file is compiled for the baseline x86-64 whatever ACUAV_ARCH says, so that the check
// itself runs on any CPU; it runs as a constructor, before main() and before the module init
// of the Python package, whose code may already use the level's instructions. Without
// ACUAV_ARCH_LEVEL (2, 3 or 4) it compiles to nothing.
#if defined(ACUAV_ARCH_LEVEL)
#include <cstdio>
#include <cstdlib>

namespace {

/// The level's main extensions, by the feature names that GCC >= 12 and Clang >= 14 both know
/// (the level names themselves, "x86-64-v3", are GCC's only): v2 SSE3 .. SSE4.2 and POPCNT,
/// v3 AVX, AVX2, FMA, BMI1/2, v4 AVX-512 F, BW, CD, DQ, VL.
bool cpuHasLevel(int level) {
  __builtin_cpu_init();  // constructors may run before libgcc's CPU detection
  bool ok = __builtin_cpu_supports("popcnt") && __builtin_cpu_supports("sse3") &&
            __builtin_cpu_supports("ssse3") && __builtin_cpu_supports("sse4.1") &&
            __builtin_cpu_supports("sse4.2");
  if (level >= 3)
    ok = ok && __builtin_cpu_supports("avx") && __builtin_cpu_supports("avx2") &&
         __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi") && __builtin_cpu_supports("bmi2");
  if (level >= 4)
    ok = ok && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
         __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
         __builtin_cpu_supports("avx512vl");
  return ok;
}

// Priority 101: before the constructors of the other translation units (which are compiled
// for the level).
__attribute__((constructor(101))) void acuavRequireArch() {
  if (cpuHasLevel(ACUAV_ARCH_LEVEL)) return;
  std::fprintf(stderr,
               "acuav: this build was configured with -DACUAV_ARCH=x86-64-v%d and needs a CPU with "
               "that instruction set (v2: SSE4.2, POPCNT; v3: also AVX2, FMA, BMI2; v4: also "
               "AVX-512), which this CPU lacks. Rebuild without ACUAV_ARCH (the portable default) "
               "to run here (docs/cluster.md).\n",
               ACUAV_ARCH_LEVEL);
  std::_Exit(1);
}

}  // namespace
#endif
