// Links acuav::acuav from an installed prefix and checks the hover trim (Eqs. 6.1-6.2).
#include <acuav/acuav.hpp>
#include <cmath>
#include <cstdio>

int main() {
  const acuav::Model model;
  const acuav::HoverTrim t = acuav::hoverTrim(model);
  std::printf("acuav %s: hover omega4 = %.4f rad/s, T243 = %.5f N m\n", ACUAV_VERSION, t.omega4, t.T243);
  return std::abs(t.omega4 - 627.79) < 0.01 ? 0 : 1;
}
