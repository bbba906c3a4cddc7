// The translation unit that builds tests/test_pch.hpp into the precompiled header that the test
// files reuse (-DACUAV_TEST_PCH=ON, tests/CMakeLists.txt). It is not a test, and it defines
// nothing: the explicit instantiations live in acuav::compiled (src/compiled/).
