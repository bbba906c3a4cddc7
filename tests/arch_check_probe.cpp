// The probe of tests/arch_check_test.sh: src/arch_check.cpp built for x86-64-v4 (AVX-512) and
// this main(), which prints one line when the start-up check lets the program run.
#include <cstdio>

int main() {
  std::puts("acuav arch probe: main reached");
  return 0;
}
