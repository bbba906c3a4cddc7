// The translation unit that builds tests/test_pch.hpp into the precompiled header that the test
// files reuse (-DACUAV_TEST_PCH=ON, tests/CMakeLists.txt), and the one place where the dynamics
// that test_pch.hpp declares as explicit instantiations are compiled. It is not a test.
// (CMake force-includes the precompiled header first; its declarations are `extern template`,
// which an explicit instantiation definition may follow.)
ACUAV_TEST_PCH_INSTANTIATE(, double)
ACUAV_TEST_PCH_INSTANTIATE(, ::acuav::test_pch::AD10)
