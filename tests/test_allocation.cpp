// Zero heap allocations in the dynamics paths, counted by replacing the global operator
// new / delete of this test program, and Eigen's own aligned_malloc (which calls std::malloc,
// not operator new) caught with EIGEN_RUNTIME_NO_MALLOC: a forbidden Eigen allocation fails
// eigen_assert, which this file counts instead of aborting.
#include <atomic>
#include <cstdlib>
#include <new>

namespace alloc_test {
inline std::atomic<long> new_calls{0};         // operator new / new[] (all overloads)
inline std::atomic<long> eigen_violations{0};  // Eigen heap allocation while forbidden
inline void eigenAssertFailed() { ++eigen_violations; }
}  // namespace alloc_test

#define EIGEN_RUNTIME_NO_MALLOC
#define eigen_assert(x) ((x) ? static_cast<void>(0) : ::alloc_test::eigenAssertFailed())

#include <catch2/catch.hpp>

#include "acuav/acuav.hpp"
#include "acuav/control/computed_torque.hpp"
#include "acuav/dynamics/reduced_dynamics.hpp"
#include "acuav/dynamics/structured_solve.hpp"
#if __has_include("acuav/integration/rk4.hpp")
#include "acuav/integration/rk4.hpp"
#define ACUAV_TEST_HAVE_RK4 1
#endif

// ---- the counting global allocation functions ------------------------------------------------
namespace {
void* countedAlloc(std::size_t n) {
  ++alloc_test::new_calls;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* countedAlignedAlloc(std::size_t n, std::align_val_t al) {
  ++alloc_test::new_calls;
  const std::size_t a = static_cast<std::size_t>(al);
  if (void* p = std::aligned_alloc(a, (n + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
}  // namespace
void* operator new(std::size_t n) { return countedAlloc(n); }
void* operator new[](std::size_t n) { return countedAlloc(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++alloc_test::new_calls;
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  ++alloc_test::new_calls;
  return std::malloc(n ? n : 1);
}
void* operator new(std::size_t n, std::align_val_t al) { return countedAlignedAlloc(n, al); }
void* operator new[](std::size_t n, std::align_val_t al) { return countedAlignedAlloc(n, al); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace {
using Vq = acuav::VecQ<double>;
using Vt = acuav::VecTau<double>;

struct Counts {
  long news;
  long eigen;
};

/// Runs f() `reps` times with Eigen's heap forbidden; returns the allocations it made.
template <typename F> Counts countAllocations(F&& f, int reps = 10) {
  const long n0 = alloc_test::new_calls.load(), e0 = alloc_test::eigen_violations.load();
  Eigen::internal::set_is_malloc_allowed(false);
  for (int i = 0; i < reps; ++i) f();
  Eigen::internal::set_is_malloc_allowed(true);
  return {alloc_test::new_calls.load() - n0, alloc_test::eigen_violations.load() - e0};
}

struct State {
  Vq q, qd;
  Vt Q;
  State() {
    q << 1.0, 2.0, 3.0, 0.1, -0.2, 0.3, 0.15, -0.25, 0.4, 1.1;
    qd << 0.5, -0.3, 0.2, 0.3, -0.2, 0.1, 0.4, -0.5, -640.0, 620.0;
    Q << 0.01, -0.02, -0.61, 0.60;
  }
};
}  // namespace

TEST_CASE("the counting hooks see an allocation (self-test of this file)", "[allocation]") {
  const Counts c = countAllocations([] {
    auto* p = new int(3);
    delete p;
  });
  CHECK(c.news == 10);
  Eigen::internal::set_is_malloc_allowed(false);
  const long e0 = alloc_test::eigen_violations.load();
  Eigen::VectorXd v(50);  // a dynamic Eigen vector: aligned_malloc, not operator new
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(alloc_test::eigen_violations.load() - e0 >= 1);
  v.setZero();
}

TEST_CASE("forwardDynamics with a data makes no heap allocation", "[allocation]") {
  const State s;
  acuav::Data data;
  double sink = 0;
  for (const acuav::LoadOptions opt : {acuav::LoadOptions::none(), acuav::LoadOptions::all()}) {
    const acuav::Model model = acuav::Model().withLoads(opt);
    const Counts c = countAllocations([&] {
      const auto r = acuav::forwardDynamics(model, data, s.q, s.qd, s.Q);
      sink += r.qdd[0] + r.R[0];
    });
    CHECK(c.news == 0);
    CHECK(c.eigen == 0);
  }
  CHECK(std::isfinite(sink));
}

TEST_CASE("reducedDynamics with a data makes no heap allocation", "[allocation]") {
  const State s;
  acuav::Data data;
  double sink = 0;
  for (const acuav::LoadOptions opt : {acuav::LoadOptions::none(), acuav::LoadOptions::all()}) {
    const acuav::Model model = acuav::Model().withLoads(opt);
    const Counts c = countAllocations([&] { sink += acuav::reducedDynamics(model, data, s.q, s.qd, s.Q)[0]; });
    CHECK(c.news == 0);
    CHECK(c.eigen == 0);
  }
  CHECK(std::isfinite(sink));
}

TEST_CASE("one evaluation of the computed-torque controller makes no heap allocation (operator() "
          "as the integrators call it, and evaluate() with the diagnostics)", "[allocation][control]") {
  const acuav::Model model;
  const State s;
  acuav::FlightReference ref;
  ref.z.moveTo(0, 3, 1.0);
  ref.yaw.rotateTo(0.5, 4, 1.0);
  ref.x.moveTo(0, 6, 2.0);
  const acuav::ComputedTorqueController ctrl(model, ref);  // its workspace is allocated here
  double sink = 0;
  const Counts c = countAllocations([&] { sink += ctrl(1.5, s.q, s.qd)[0]; });
  CHECK(c.news == 0);
  CHECK(c.eigen == 0);
  const Counts d = countAllocations([&] { sink += ctrl.evaluate(1.5, s.q, s.qd).condition; });
  CHECK(d.news == 0);
  CHECK(d.eigen == 0);
  CHECK(std::isfinite(sink));
}

#ifdef ACUAV_TEST_HAVE_RK4
TEST_CASE("one Rk4Integrator step makes no heap allocation", "[allocation]") {
  const acuav::Model model;
  const State s;
  acuav::Rk4Integrator<acuav::ConstantTorque> rk4(model, acuav::ConstantTorque{s.Q});
  acuav::VecX x;
  x << s.q, s.qd;
  const Counts c = countAllocations([&] { rk4.step(0.0, x, 1e-4); });
  CHECK(c.news == 0);
  CHECK(c.eigen == 0);
  CHECK(x.allFinite());
}
#endif
