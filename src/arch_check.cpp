// The start-up check of a build for an x86-64 level (CMake option ACUAV_ARCH, CMakeLists.txt).
// This file is compiled for the baseline x86-64 whatever ACUAV_ARCH says, so that the check
// itself runs on any CPU; it runs as a constructor, before main() and before the module init
// of the Python package, whose code may already use the level's instructions. Without
// ACUAV_ARCH_LEVEL (2, 3 or 4) it compiles to nothing.
#if defined(ACUAV_ARCH_LEVEL)
#include <cpuid.h>

#include <cstdio>
#include <cstdlib>

namespace {

/// Whether the CPU (and the OS, for the AVX register state) has every feature of the x86-64
/// psABI level `level` (GCC's -march=x86-64-vN):
///   v2: CMPXCHG16B, LAHF/SAHF, POPCNT, SSE3, SSSE3, SSE4.1, SSE4.2;
///   v3: v2 and AVX, AVX2, BMI1, BMI2, F16C, FMA, LZCNT, MOVBE, with YMM state enabled (XCR0);
///   v4: v3 and AVX-512 F, BW, CD, DQ, VL, with ZMM state enabled.
bool cpuHasLevel(int level) {
  unsigned a = 0, b = 0, c1 = 0, d = 0;
  if (!__get_cpuid(1, &a, &b, &c1, &d)) return false;
  unsigned c8 = 0;
  if (!__get_cpuid(0x80000001U, &a, &b, &c8, &d)) return false;
  const auto bit = [](unsigned reg, int n) { return ((reg >> n) & 1U) != 0; };
  bool ok = bit(c1, 0) && bit(c1, 9) && bit(c1, 13) && bit(c1, 19) && bit(c1, 20) && bit(c1, 23) &&
            bit(c8, 0);  // SSE3 SSSE3 CX16 SSE4.1 SSE4.2 POPCNT, LAHF
  if (level < 3 || !ok) return ok;
  unsigned b7 = 0, c7 = 0;
  if (!__get_cpuid_count(7, 0, &a, &b7, &c7, &d)) return false;
  ok = bit(c1, 12) && bit(c1, 22) && bit(c1, 28) && bit(c1, 29) && bit(c8, 5) &&  // FMA MOVBE AVX F16C LZCNT
       bit(b7, 3) && bit(b7, 5) && bit(b7, 8);                                    // BMI1 AVX2 BMI2
  if (!ok || !bit(c1, 27)) return false;  // OSXSAVE: XGETBV says which register state the OS saves
  unsigned xcr0_lo = 0, xcr0_hi = 0;
  __asm__ volatile("xgetbv" : "=a"(xcr0_lo), "=d"(xcr0_hi) : "c"(0));
  if ((xcr0_lo & 0x6U) != 0x6U) return false;  // XMM and YMM
  if (level < 4) return true;
  return bit(b7, 16) && bit(b7, 17) && bit(b7, 28) && bit(b7, 30) && bit(b7, 31) &&  // F DQ CD BW VL
         (xcr0_lo & 0xE0U) == 0xE0U;  // opmask, ZMM_Hi256, Hi16_ZMM
}

// Priority 101: before the constructors of the other translation units (which are compiled
// for the level).
__attribute__((constructor(101))) void acuavRequireArch() {
  if (cpuHasLevel(ACUAV_ARCH_LEVEL)) return;
  std::fprintf(stderr,
               "acuav: this build was configured with -DACUAV_ARCH=x86-64-v%d and needs a CPU with "
               "that instruction set (v2: SSE4.2, POPCNT, CMPXCHG16B; v3: also AVX2, FMA, BMI2, "
               "LZCNT, MOVBE, F16C; v4: also AVX-512), which this CPU lacks. Rebuild without "
               "ACUAV_ARCH (the portable default) to run here (docs/cluster.md).\n",
               ACUAV_ARCH_LEVEL);
  std::_Exit(1);
}

}  // namespace
#endif
