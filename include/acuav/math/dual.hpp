/// \file dual.hpp
/// \brief A forward-mode dual number with N fixed directions, Dual<N> = v + sum_i d_i eps_i,
///        for the controller's derivative pass (control/extended_control_matrices.hpp).
///
/// Why not Eigen::AutoDiffScalar: that scalar is a general expression template (its derivative
/// vector may be any Eigen expression), and in Release the fixed five-direction case still calls
/// non-inlined assignment loops and builds temporaries for most scalar operations: the
/// controller's pass took 16x its double pass (callgrind, docs/performance.md). Dual<N> is a
/// plain struct (a double and a double[N]) with inline operators, so each operation is the
/// 1 + N (or 1 + 2N) flops it needs. It supports exactly what the core's templated code uses:
/// + - * / (with another Dual or a double), comparisons on the value, sin, cos, sqrt, abs and
/// `value()`; Eigen sees it through NumTraits and ScalarBinaryOpTraits (below).
///
/// Limitation, as for Eigen::AutoDiffScalar: comparisons look at the value only, and Eigen's
/// triangular vector solves above 8 unknowns (or of dynamic size) skip a right-hand-side entry
/// whose value is exactly zero, dropping its derivatives. The core never hands a Dual to them:
/// its solves are hand-written substitutions (detail::choleskySolveInPlace, direct_dynamics.hpp).
/// tests/test_dual.cpp checks every operation against closed-form derivatives and the whole
/// reduced split against Eigen::AutoDiffScalar.
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <limits>

// Every operation is small and runs inside Eigen's coefficient loops: forced inline, as Eigen
// does for its own scalar functors (EIGEN_STRONG_INLINE is only a hint on GCC).
#if defined(__GNUC__) || defined(__clang__)
#define ACUAV_DUAL_INLINE inline __attribute__((always_inline))
#else
#define ACUAV_DUAL_INLINE inline
#endif

namespace acuav {

/// A value and its derivatives along N fixed directions (forward mode).
/// The derivatives come first and the struct is 16-byte aligned, so that d[0..1], d[2..3], ...
/// are aligned pairs for SSE2 in every operation (with the value first they were not, and the
/// vectorizer's loads and stores of one Dual could straddle each other).
template <int N>
struct alignas(16) Dual {
  static_assert(N > 0, "Dual<N> needs at least one direction");
  using Derivatives = Eigen::Matrix<double, N, 1>;

  double d[N];  ///< d v / d eps_i, i = 0..N-1
  double v;     ///< the value

  /// Uninitialized, as a double (and as Eigen's fixed-size matrices of it): trivial on purpose.
  // cppcheck-suppress uninitMemberVar
  Dual() = default;
  /// A constant (all derivatives zero); implicit, as for a double.
  Dual(double value) : d{}, v(value) {}  // NOLINT(google-explicit-constructor): a scalar type
  /// A value with its derivatives.
  Dual(double value, const Derivatives& der) : v(value) {
    for (int i = 0; i < N; ++i) d[i] = der[i];
  }

  double value() const { return v; }
  /// The derivatives as an Eigen vector (a copy).
  Derivatives derivatives() const { return Eigen::Map<const Derivatives>(d); }

  ACUAV_DUAL_INLINE Dual& operator+=(const Dual& o) {
    v += o.v;
    for (int i = 0; i < N; ++i) d[i] += o.d[i];
    return *this;
  }
  ACUAV_DUAL_INLINE Dual& operator-=(const Dual& o) {
    v -= o.v;
    for (int i = 0; i < N; ++i) d[i] -= o.d[i];
    return *this;
  }
  ACUAV_DUAL_INLINE Dual& operator*=(const Dual& o) {
    for (int i = 0; i < N; ++i) d[i] = d[i] * o.v + v * o.d[i];
    v *= o.v;
    return *this;
  }
  ACUAV_DUAL_INLINE Dual& operator/=(const Dual& o) {
    const double b = o.v, inv = 1.0 / b;  // o may be *this: read it first
    v /= b;  // the quotient, rounded as the double division; (a/b)' = (a' - (a/b) b') / b
    for (int i = 0; i < N; ++i) d[i] = (d[i] - v * o.d[i]) * inv;
    return *this;
  }
  ACUAV_DUAL_INLINE Dual& operator+=(double o) {
    v += o;
    return *this;
  }
  ACUAV_DUAL_INLINE Dual& operator-=(double o) {
    v -= o;
    return *this;
  }
  ACUAV_DUAL_INLINE Dual& operator*=(double o) {
    v *= o;
    for (int i = 0; i < N; ++i) d[i] *= o;
    return *this;
  }
  ACUAV_DUAL_INLINE Dual& operator/=(double o) { return *this *= 1.0 / o; }
};

template <int N> ACUAV_DUAL_INLINE Dual<N> operator+(const Dual<N>& a) { return a; }
template <int N> ACUAV_DUAL_INLINE Dual<N> operator-(const Dual<N>& a) {
  Dual<N> r;
  r.v = -a.v;
  for (int i = 0; i < N; ++i) r.d[i] = -a.d[i];
  return r;
}
template <int N> ACUAV_DUAL_INLINE Dual<N> operator+(Dual<N> a, const Dual<N>& b) { return a += b; }
template <int N> ACUAV_DUAL_INLINE Dual<N> operator-(Dual<N> a, const Dual<N>& b) { return a -= b; }
template <int N> ACUAV_DUAL_INLINE Dual<N> operator*(const Dual<N>& a, const Dual<N>& b) {
  Dual<N> r;
  r.v = a.v * b.v;
  for (int i = 0; i < N; ++i) r.d[i] = a.d[i] * b.v + a.v * b.d[i];
  return r;
}
template <int N> ACUAV_DUAL_INLINE Dual<N> operator/(Dual<N> a, const Dual<N>& b) { return a /= b; }
template <int N> ACUAV_DUAL_INLINE Dual<N> operator+(Dual<N> a, double b) { return a += b; }
template <int N> ACUAV_DUAL_INLINE Dual<N> operator+(double a, Dual<N> b) { return b += a; }
template <int N> ACUAV_DUAL_INLINE Dual<N> operator-(Dual<N> a, double b) { return a -= b; }
template <int N> ACUAV_DUAL_INLINE Dual<N> operator-(double a, const Dual<N>& b) {
  Dual<N> r = -b;
  r.v += a;
  return r;
}
template <int N> ACUAV_DUAL_INLINE Dual<N> operator*(Dual<N> a, double b) { return a *= b; }
template <int N> ACUAV_DUAL_INLINE Dual<N> operator*(double a, Dual<N> b) { return b *= a; }
template <int N> ACUAV_DUAL_INLINE Dual<N> operator/(Dual<N> a, double b) { return a /= b; }
template <int N> ACUAV_DUAL_INLINE Dual<N> operator/(double a, const Dual<N>& b) {
  Dual<N> r;
  r.v = a / b.v;
  const double s = -r.v / b.v;  // d(a/b) = -a/b^2 db
  for (int i = 0; i < N; ++i) r.d[i] = s * b.d[i];
  return r;
}

// Comparisons look at the value only (branches of the dynamics are taken on values).
template <int N> ACUAV_DUAL_INLINE bool operator<(const Dual<N>& a, const Dual<N>& b) { return a.v < b.v; }
template <int N> ACUAV_DUAL_INLINE bool operator<(const Dual<N>& a, double b) { return a.v < b; }
template <int N> ACUAV_DUAL_INLINE bool operator<(double a, const Dual<N>& b) { return a < b.v; }
template <int N> ACUAV_DUAL_INLINE bool operator<=(const Dual<N>& a, const Dual<N>& b) { return a.v <= b.v; }
template <int N> ACUAV_DUAL_INLINE bool operator<=(const Dual<N>& a, double b) { return a.v <= b; }
template <int N> ACUAV_DUAL_INLINE bool operator<=(double a, const Dual<N>& b) { return a <= b.v; }
template <int N> ACUAV_DUAL_INLINE bool operator>(const Dual<N>& a, const Dual<N>& b) { return a.v > b.v; }
template <int N> ACUAV_DUAL_INLINE bool operator>(const Dual<N>& a, double b) { return a.v > b; }
template <int N> ACUAV_DUAL_INLINE bool operator>(double a, const Dual<N>& b) { return a > b.v; }
template <int N> ACUAV_DUAL_INLINE bool operator>=(const Dual<N>& a, const Dual<N>& b) { return a.v >= b.v; }
template <int N> ACUAV_DUAL_INLINE bool operator>=(const Dual<N>& a, double b) { return a.v >= b; }
template <int N> ACUAV_DUAL_INLINE bool operator>=(double a, const Dual<N>& b) { return a >= b.v; }
template <int N> ACUAV_DUAL_INLINE bool operator==(const Dual<N>& a, const Dual<N>& b) { return a.v == b.v; }
template <int N> ACUAV_DUAL_INLINE bool operator==(const Dual<N>& a, double b) { return a.v == b; }
template <int N> ACUAV_DUAL_INLINE bool operator==(double a, const Dual<N>& b) { return a == b.v; }
template <int N> ACUAV_DUAL_INLINE bool operator!=(const Dual<N>& a, const Dual<N>& b) { return a.v != b.v; }
template <int N> ACUAV_DUAL_INLINE bool operator!=(const Dual<N>& a, double b) { return a.v != b; }
template <int N> ACUAV_DUAL_INLINE bool operator!=(double a, const Dual<N>& b) { return a != b.v; }

/// f(a) with f(a.v) = fv and f'(a.v) = slope.
template <int N> ACUAV_DUAL_INLINE Dual<N> dualChain(const Dual<N>& a, double fv, double slope) {
  Dual<N> r;
  r.v = fv;
  for (int i = 0; i < N; ++i) r.d[i] = slope * a.d[i];
  return r;
}
template <int N> ACUAV_DUAL_INLINE Dual<N> sin(const Dual<N>& a) { return dualChain(a, std::sin(a.v), std::cos(a.v)); }
template <int N> ACUAV_DUAL_INLINE Dual<N> cos(const Dual<N>& a) { return dualChain(a, std::cos(a.v), -std::sin(a.v)); }
/// sqrt; its derivative is infinite at 0, as for the double function.
template <int N> ACUAV_DUAL_INLINE Dual<N> sqrt(const Dual<N>& a) {
  const double s = std::sqrt(a.v);
  return dualChain(a, s, 0.5 / s);
}
/// |a| with the derivative sign(a) a' (+a' at a = 0, as Eigen::AutoDiffScalar); |-0| = +0.
template <int N> ACUAV_DUAL_INLINE Dual<N> abs(const Dual<N>& a) {
  Dual<N> r = a.v < 0 ? -a : a;
  r.v = std::abs(a.v);
  return r;
}
template <int N> ACUAV_DUAL_INLINE Dual<N> abs2(const Dual<N>& a) { return a * a; }
template <int N> ACUAV_DUAL_INLINE bool isfinite(const Dual<N>& a) { return std::isfinite(a.v); }
/// For Eigen's complex-aware paths (a real scalar: conj is the identity).
template <int N> ACUAV_DUAL_INLINE const Dual<N>& conj(const Dual<N>& a) { return a; }
template <int N> ACUAV_DUAL_INLINE const Dual<N>& real(const Dual<N>& a) { return a; }
template <int N> ACUAV_DUAL_INLINE Dual<N> imag(const Dual<N>&) { return Dual<N>(0.0); }

}  // namespace acuav

namespace Eigen {

template <int N>
struct NumTraits<acuav::Dual<N>> : GenericNumTraits<acuav::Dual<N>> {
  using Real = acuav::Dual<N>;
  using NonInteger = acuav::Dual<N>;
  using Nested = acuav::Dual<N>;
  using Literal = double;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 0,  // trivially constructible, as double
    ReadCost = N + 1,
    AddCost = N + 1,
    MulCost = 2 * N + 1
  };
  static inline Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static inline Real dummy_precision() { return Real(NumTraits<double>::dummy_precision()); }
  static inline Real highest() { return Real(std::numeric_limits<double>::max()); }
  static inline Real lowest() { return Real(std::numeric_limits<double>::lowest()); }
  static inline int digits10() { return NumTraits<double>::digits10(); }
  static inline Real infinity() { return Real(std::numeric_limits<double>::infinity()); }
  static inline Real quiet_NaN() { return Real(std::numeric_limits<double>::quiet_NaN()); }
  static inline int min_exponent() { return std::numeric_limits<double>::min_exponent; }
  static inline int max_exponent() { return std::numeric_limits<double>::max_exponent; }
};

// Dual (op) double and double (op) Dual in Eigen expressions give a Dual.
template <int N, typename BinaryOp>
struct ScalarBinaryOpTraits<acuav::Dual<N>, double, BinaryOp> {
  using ReturnType = acuav::Dual<N>;
};
template <int N, typename BinaryOp>
struct ScalarBinaryOpTraits<double, acuav::Dual<N>, BinaryOp> {
  using ReturnType = acuav::Dual<N>;
};

}  // namespace Eigen
