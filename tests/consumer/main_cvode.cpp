// Links acuav::cvode from an installed prefix: the SUNDIALS dependency must resolve.
#include <acuav/acuav.hpp>
#include <acuav/integration/cvode.hpp>
#include <cstdio>

int main() {
  std::printf("acuav::cvode linked\n");
  return 0;
}
