// The C++ side of benchmarks/bench_python.py: times the plain C++ loop that the Python calls
// are compared with, on the same inputs.
//   python_reference dynamics STATES.bin REPEATS
//     STATES.bin: N rows of 24 doubles (q, qd, tau), native byte order. Prints the median wall
//     time of one loop of forwardDynamics over the N rows (one workspace, as the binding) [s].
//   python_reference rk4-step STEPS REPEATS
//     Prints the median time of one Rk4Integrator::step of 1 ms from hover, held torques [s].
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "acuav/dynamics/trim.hpp"
#include "acuav/integration/rk4.hpp"

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Held {
  const acuav::VecTau<double>* tau;
  acuav::VecTau<double> operator()(double, const acuav::VecQ<double>&, const acuav::VecQ<double>&) const {
    return *tau;
  }
};

}  // namespace

int main(int argc, char** argv) {
  using clock = std::chrono::steady_clock;
  if (argc != 4) {
    std::fprintf(stderr, "usage: python_reference dynamics STATES.bin REPEATS | rk4-step STEPS REPEATS\n");
    return 2;
  }
  const std::string mode = argv[1];
  const int repeats = std::atoi(argv[3]);
  const acuav::Model model;
  std::vector<double> times;
  if (mode == "dynamics") {
    std::ifstream in(argv[2], std::ios::binary);
    std::vector<double> rows;
    double v;
    while (in.read(reinterpret_cast<char*>(&v), sizeof v)) rows.push_back(v);
    const std::size_t n = rows.size() / 24;
    std::vector<double> qdd(n * 10), R(n * 20);  // the layout of the Python result
    acuav::Data ws;
    for (int r = 0; r < repeats; ++r) {
      const auto t0 = clock::now();
      for (std::size_t i = 0; i < n; ++i) {
        const acuav::VecQ<double> q = Eigen::Map<const acuav::VecQ<double>>(&rows[i * 24]);
        const acuav::VecQ<double> qd = Eigen::Map<const acuav::VecQ<double>>(&rows[i * 24 + 10]);
        const acuav::VecTau<double> Q = Eigen::Map<const acuav::VecTau<double>>(&rows[i * 24 + 20]);
        const acuav::DynamicsResult res = acuav::forwardDynamics(model, ws, q, qd, Q);
        Eigen::Map<acuav::VecQ<double>>(qdd.data() + i * 10) = res.qdd;
        Eigen::Map<acuav::VecR<double>>(R.data() + i * 20) = res.R;
      }
      times.push_back(std::chrono::duration<double>(clock::now() - t0).count());
    }
    std::printf("%.9g %zu %.17g\n", median(times), n, n ? R[n * 20 - 1] : 0.0);
  } else if (mode == "rk4-step") {
    const long steps = std::atol(argv[2]);
    const acuav::HoverTrim trim = acuav::hoverTrim(model);
    acuav::VecQ<double> q, qd;
    acuav::hoverState(trim, q, qd);
    const acuav::VecTau<double> tau(0, 0, trim.T233, trim.T243);
    acuav::Rk4Integrator<Held> rk4(model, Held{&tau});
    for (int r = 0; r < repeats; ++r) {
      acuav::VecX x = acuav::stackState(q, qd);
      const auto t0 = clock::now();
      for (long k = 0; k < steps; ++k) rk4.step(static_cast<double>(k) * 1e-3, x, 1e-3);
      times.push_back(std::chrono::duration<double>(clock::now() - t0).count() / static_cast<double>(steps));
      if (!x.allFinite()) return 1;
    }
    std::printf("%.9g\n", median(times));
  } else {
    std::fprintf(stderr, "python_reference: unknown mode '%s'\n", mode.c_str());
    return 2;
  }
  return 0;
}
