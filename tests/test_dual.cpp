// acuav::Dual<N> (math/dual.hpp), the controller's forward-mode scalar, against closed-form
// derivatives of each operation and of compositions (the chain rule by hand), against central
// differences of a scalar composition, and against Eigen::AutoDiffScalar on Eigen expressions
// (products, cross, norm, dot, a triangular solve: an independent implementation). The controller's position pass in Dual<1> is compared with the dense 30x30 path in
// Eigen::AutoDiffScalar by tests/test_control_structured.cpp.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <unsupported/Eigen/AutoDiff>

#include <cmath>
#include <random>

#include "acuav/math/dual.hpp"

namespace {

using D3 = acuav::Dual<3>;
using Der3 = Eigen::Vector3d;

/// x seeded with direction i of three.
D3 seed(double x, int i) {
  Der3 d = Der3::Zero();
  d[i] = 1;
  return D3(x, d);
}

/// A test function of three variables, written once for any scalar: every Dual operation and
/// function appears (with double operands on both sides).
template <typename S> S mix(const S& a, const S& b, const S& c) {
  using std::abs;
  using std::cos;
  using std::sin;
  using std::sqrt;
  S r = a * b - c / a + 2.0 * sin(b) * cos(c) - abs(c) / 3.0 + sqrt(a * a + 1.0);
  r += 1.5 - b;
  r -= 0.5 * c;
  r *= a;
  r /= (2.0 + b * b);
  return 1.0 / (r - 7.0) + (-r) * 0.25 + (3.0 - c);
}

}  // namespace

TEST_CASE("Dual: each operation against its closed-form derivative", "[dual]") {
  const double a = 0.7, b = -1.3;
  const D3 x = seed(a, 0), y = seed(b, 1);
  auto check = [](const D3& r, double v, double da, double db) {
    CHECK(r.value() == Approx(v).epsilon(1e-15));
    CHECK(r.d[0] == Approx(da).epsilon(1e-15).margin(1e-15));
    CHECK(r.d[1] == Approx(db).epsilon(1e-15).margin(1e-15));  // z /= y rounds a b / b
    CHECK(r.d[2] == 0.0);
  };
  check(x + y, a + b, 1, 1);
  check(x - y, a - b, 1, -1);
  check(x * y, a * b, b, a);
  check(x / y, a / b, 1 / b, -a / (b * b));
  check(-x, -a, -1, 0);
  check(x + 2.0, a + 2, 1, 0);
  check(2.0 + x, a + 2, 1, 0);
  check(x - 2.0, a - 2, 1, 0);
  check(2.0 - x, 2 - a, -1, 0);
  check(x * 3.0, 3 * a, 3, 0);
  check(3.0 * x, 3 * a, 3, 0);
  check(x / 4.0, a / 4, 0.25, 0);
  check(4.0 / y, 4 / b, 0, -4 / (b * b));
  check(sin(x), std::sin(a), std::cos(a), 0);
  check(cos(y), std::cos(b), 0, -std::sin(b));
  check(sqrt(x), std::sqrt(a), 0.5 / std::sqrt(a), 0);
  check(abs(y), -b, 0, -1);  // b < 0: |b|' = -b'
  check(abs(x), a, 1, 0);
  D3 z = x;
  z *= y;
  check(z, a * b, b, a);
  z /= y;  // back to x
  check(z, a, 1, 0);
  // Aliased operands: (x x)' = 2 x x', (x / x)' = 0.
  z = x;
  const D3& same = z;  // the operand is *this (through a reference: z *= z is a -Wself-assign)
  z *= same;
  check(z, a * a, 2 * a, 0);
  z = x;
  z /= same;
  check(z, 1, 0, 0);
  // At zero: |0| = +0 with derivative +a' (as AutoDiffScalar), sqrt(0) has an infinite slope.
  const D3 zero = seed(0.0, 0), mzero = -seed(0.0, 0);
  CHECK(abs(zero).d[0] == 1.0);
  CHECK_FALSE(std::signbit(abs(mzero).value()));
  CHECK(std::isinf(sqrt(zero).d[0]));
  // Comparisons use the value only.
  CHECK(x > y);
  CHECK(x >= 0.7);
  CHECK(0.7 <= x);
  CHECK(x == 0.7);
  CHECK(y != x);
  CHECK(y < 0.0);
  CHECK(D3(5.0).d[1] == 0.0);  // a constant has no derivatives
}

TEST_CASE("Dual: a composition against its derivative by hand (chain rule) and central differences", "[dual]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.2, 1.5);
  for (int k = 0; k < 50; ++k) {
    const double a = u(rng), b = u(rng) - 2.0, c = u(rng) - 1.7;  // c in [-1.5, -0.2): |c| smooth
    const D3 r = mix(seed(a, 0), seed(b, 1), seed(c, 2));
    CHECK(r.value() == Approx(mix(a, b, c)).epsilon(1e-15));
    const double x[3] = {a, b, c};
    for (int i = 0; i < 3; ++i) {
      // Central differences, step 1e-5: truncation ~1e-10 for these smooth terms (c stays
      // 0.2 away from 0, where |c| has its kink).
      double xp[3] = {x[0], x[1], x[2]}, xm[3] = {x[0], x[1], x[2]};
      const double h = 1e-5;
      xp[i] += h;
      xm[i] -= h;
      const double fd = (mix(xp[0], xp[1], xp[2]) - mix(xm[0], xm[1], xm[2])) / (2 * h);
      CHECK(r.d[i] == Approx(fd).epsilon(1e-8).margin(1e-9));
    }
  }
  // By hand: f = sin(a b) / sqrt(a), df/da = b cos(ab)/sqrt(a) - sin(ab)/(2 a^1.5).
  const double a = 0.9, b = 0.4;
  const D3 f = sin(seed(a, 0) * seed(b, 1)) / sqrt(seed(a, 0));
  CHECK(f.d[0] == Approx(b * std::cos(a * b) / std::sqrt(a) - std::sin(a * b) / (2 * std::pow(a, 1.5))).epsilon(1e-14));
  CHECK(f.d[1] == Approx(a * std::cos(a * b) / std::sqrt(a)).epsilon(1e-14));
}

TEST_CASE("Dual: Eigen expressions against Eigen::AutoDiffScalar (an independent implementation)", "[dual]") {
  using AD = Eigen::AutoDiffScalar<Der3>;
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0, 1);
  Eigen::Matrix3d A0, L0;
  Eigen::Vector3d v0;
  for (int i = 0; i < 3; ++i) {
    v0[i] = n(rng);
    for (int j = 0; j < 3; ++j) A0(i, j) = n(rng);
  }
  L0 = A0.triangularView<Eigen::Lower>();
  L0.diagonal().array() += 3.0;
  // Each entry depends on the three directions in a fixed pattern.
  Eigen::Matrix<D3, 3, 3> A, L;
  Eigen::Matrix<AD, 3, 3> Aa, La;
  Eigen::Matrix<D3, 3, 1> v;
  Eigen::Matrix<AD, 3, 1> va;
  for (int i = 0; i < 3; ++i) {
    const Der3 dv = Der3(1.0 + i, -0.5 * i, 0.25);
    v[i] = D3(v0[i], dv);
    va[i] = AD(v0[i], dv);
    for (int j = 0; j < 3; ++j) {
      const Der3 d = Der3(i - j, 0.3 * (i + j), 1.0 / (1 + i + j));
      A(i, j) = D3(A0(i, j), d);
      Aa(i, j) = AD(A0(i, j), d);
      L(i, j) = D3(L0(i, j), j <= i ? d : Der3::Zero());
      La(i, j) = AD(L0(i, j), j <= i ? d : Der3::Zero());
    }
  }
  // Step by step (one long AutoDiffScalar expression trips GCC's -Wmaybe-uninitialized).
  const Eigen::Matrix<D3, 3, 1> p = A * (A.transpose() * v), c = v.cross(A.col(1));
  const Eigen::Matrix<D3, 3, 1> s = L.triangularView<Eigen::Lower>().solve(v);
  const Eigen::Matrix<D3, 3, 1> r = (p + 2.0 * c) / v.norm() - s;
  const Eigen::Matrix<AD, 3, 1> pa = Aa * (Aa.transpose() * va), ca = va.cross(Aa.col(1));
  const Eigen::Matrix<AD, 3, 1> sa = La.triangularView<Eigen::Lower>().solve(va);
  const AD norm_a = va.norm();
  Eigen::Matrix<AD, 3, 1> ra;
  for (int i = 0; i < 3; ++i) ra[i] = (pa[i] + 2.0 * ca[i]) / norm_a - sa[i];
  for (int i = 0; i < 3; ++i) {
    CHECK(r[i].value() == Approx(ra[i].value()).epsilon(1e-14));
    for (int k = 0; k < 3; ++k)
      CHECK(r[i].d[k] == Approx(ra[i].derivatives()[k]).epsilon(1e-13).margin(1e-14));
  }
  const D3 dot = v.dot(A.row(2).transpose());
  const AD dota = va.dot(Aa.row(2).transpose());
  CHECK((dot.derivatives() - dota.derivatives()).cwiseAbs().maxCoeff() < 1e-14);
}
