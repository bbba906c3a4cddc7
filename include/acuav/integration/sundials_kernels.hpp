/// \file sundials_kernels.hpp
/// \brief Fixed-size replacements for the SUNDIALS 6.4 kernels that CVODE calls on every step
///        of a problem of length N: the serial N_Vector operations, the dense SUNMatrix copy,
///        scale-add-identity, zero and clone, and a dense LU SUNLinearSolver. Included by
///        integration/cvode.hpp (CvodeOptions::optimized_kernels).
///
/// Why: Debian's libsundials 6.4.1+dfsg1-3 is compiled without optimisation, so its 20-element
/// loops cost several times what they cost at -O2 (docs/performance.md, "CVODE: the open-loop
/// scenario"). These kernels are the same loops with the length a compile-time constant,
/// compiled with the rest of acuav.
///
/// Bit-identical by construction: every function repeats the SUNDIALS 6.4 formula of
/// src/nvector/serial/nvector_serial.c, src/sunmatrix/dense/sunmatrix_dense.c,
/// src/sundials/sundials_dense.c (denseGETRF / denseGETRS) and
/// src/sunlinsol/dense/sunlinsol_dense.c: the same special cases (a == 1, b == -1, a == b,
/// z == x, ...), the same operation order, reductions summed sequentially from index 0. Without
/// floating-point contraction (no FMA in the x86-64 baseline build) each result equals
/// SUNDIALS' own bit for bit; tests/test_sim_cvode_kernels.cpp compares every kernel, and whole
/// CVODE runs, against the stock library.
///
/// What is replaced (CVODE 6.4 with a dense direct solver or the fixed-point iteration):
///  - N_Vector: linearsum, const, prod, div, scale, abs, inv, addconst, dotprod, maxnorm,
///    wrmsnorm, wrmsnormmask, min, wl2norm, l1norm, compare, invtest and the local reductions
///    (dotprodlocal, maxnormlocal, minlocal, l1normlocal, invtestlocal, wsqrsumlocal,
///    wsqrsummasklocal). The fused and vector-array operations stay NULL, as in a stock serial
///    vector, so SUNDIALS' generic fallbacks (N_VLinearCombination = N_VScale + N_VLinearSum,
///    ...) run on these kernels. constrmask and minquotient (only used with inequality
///    constraints) stay SUNDIALS' own. Clones (N_VClone, used by CVodeInit for the Nordsieck
///    array and the work vectors) copy the ops table and so inherit the kernels.
///  - SUNMatrix (dense, N x N): copy, scaleaddi, zero, and clone (the clone gets these ops too).
///  - SUNLinearSolver: newDenseLu<N>(), matrix-based SUNLINEARSOLVER_DIRECT; setup is
///    denseGETRF (partial pivoting), solve is denseGETRS; a zero pivot in column k (0-based)
///    returns SUNLS_LUFACT_FAIL with last flag k + 1, exactly as SUNLinSol_Dense.
///
/// Every callback is noexcept and allocation-free; the LU's pivots and flag are allocated
/// once by newDenseLu() and released by its free operation (SUNLinSolFree).
#pragma once

#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <cstddef>
#include <new>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "acuav/errors.hpp"

namespace acuav::detail::sundials_kernels {

static_assert(std::is_same_v<sunrealtype, double>, "sundials_kernels: SUNDIALS must use double");

/// SUNRsqrt of SUNDIALS 6.4 (sundials_math.h): 0 for x <= 0, else sqrt(x).
inline sunrealtype sunRsqrt(sunrealtype x) noexcept { return x <= 0.0 ? 0.0 : std::sqrt(x); }

/// Serial N_Vector operations for vectors of length N (N_Vector*_Serial of SUNDIALS 6.4).
template <int N>
struct VectorOps {
  static_assert(N > 0, "VectorOps: N must be positive");

  static sunrealtype* data(N_Vector v) noexcept { return NV_DATA_S(v); }

  /// z = a x + b y (N_VLinearSum_Serial, with its special cases in its order).
  static void linearSum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z) noexcept {
    if (b == 1.0 && z == y) {  // axpy: y <- a x + y
      axpy(a, data(x), data(y));
      return;
    }
    if (a == 1.0 && z == x) {  // axpy: x <- b y + x
      axpy(b, data(y), data(x));
      return;
    }
    const sunrealtype* xd = data(x);
    const sunrealtype* yd = data(y);
    sunrealtype* zd = data(z);
    if (a == 1.0 && b == 1.0) {  // VSum
      for (int i = 0; i < N; ++i) zd[i] = xd[i] + yd[i];
      return;
    }
    bool test = false;
    if ((test = (a == 1.0 && b == -1.0)) || (a == -1.0 && b == 1.0)) {  // VDiff(v2, v1)
      const sunrealtype* v1 = test ? yd : xd;
      const sunrealtype* v2 = test ? xd : yd;
      for (int i = 0; i < N; ++i) zd[i] = v2[i] - v1[i];
      return;
    }
    if ((test = (a == 1.0)) || b == 1.0) {  // VLin1(c, v1, v2): c v1 + v2
      const sunrealtype c = test ? b : a;
      const sunrealtype* v1 = test ? yd : xd;
      const sunrealtype* v2 = test ? xd : yd;
      for (int i = 0; i < N; ++i) zd[i] = (c * v1[i]) + v2[i];
      return;
    }
    if ((test = (a == -1.0)) || b == -1.0) {  // VLin2(c, v1, v2): c v1 - v2
      const sunrealtype c = test ? b : a;
      const sunrealtype* v1 = test ? yd : xd;
      const sunrealtype* v2 = test ? xd : yd;
      for (int i = 0; i < N; ++i) zd[i] = (c * v1[i]) - v2[i];
      return;
    }
    if (a == b) {  // VScaleSum
      for (int i = 0; i < N; ++i) zd[i] = a * (xd[i] + yd[i]);
      return;
    }
    if (a == -b) {  // VScaleDiff
      for (int i = 0; i < N; ++i) zd[i] = a * (xd[i] - yd[i]);
      return;
    }
    for (int i = 0; i < N; ++i) zd[i] = (a * xd[i]) + (b * yd[i]);
  }

  static void constant(sunrealtype c, N_Vector z) noexcept {
    sunrealtype* zd = data(z);
    for (int i = 0; i < N; ++i) zd[i] = c;
  }
  static void prod(N_Vector x, N_Vector y, N_Vector z) noexcept {
    const sunrealtype* xd = data(x);
    const sunrealtype* yd = data(y);
    sunrealtype* zd = data(z);
    for (int i = 0; i < N; ++i) zd[i] = xd[i] * yd[i];
  }
  static void div(N_Vector x, N_Vector y, N_Vector z) noexcept {
    const sunrealtype* xd = data(x);
    const sunrealtype* yd = data(y);
    sunrealtype* zd = data(z);
    for (int i = 0; i < N; ++i) zd[i] = xd[i] / yd[i];
  }
  /// z = c x (N_VScale_Serial: z == x scales in place; c == 1 copies; c == -1 negates).
  static void scale(sunrealtype c, N_Vector x, N_Vector z) noexcept {
    sunrealtype* xd = data(x);
    if (z == x) {
      for (int i = 0; i < N; ++i) xd[i] *= c;
      return;
    }
    sunrealtype* zd = data(z);
    if (c == 1.0) {
      for (int i = 0; i < N; ++i) zd[i] = xd[i];
    } else if (c == -1.0) {
      for (int i = 0; i < N; ++i) zd[i] = -xd[i];
    } else {
      for (int i = 0; i < N; ++i) zd[i] = c * xd[i];
    }
  }
  static void abs(N_Vector x, N_Vector z) noexcept {
    const sunrealtype* xd = data(x);
    sunrealtype* zd = data(z);
    for (int i = 0; i < N; ++i) zd[i] = std::fabs(xd[i]);
  }
  static void inv(N_Vector x, N_Vector z) noexcept {
    const sunrealtype* xd = data(x);
    sunrealtype* zd = data(z);
    for (int i = 0; i < N; ++i) zd[i] = 1.0 / xd[i];
  }
  static void addConst(N_Vector x, sunrealtype b, N_Vector z) noexcept {
    const sunrealtype* xd = data(x);
    sunrealtype* zd = data(z);
    for (int i = 0; i < N; ++i) zd[i] = xd[i] + b;
  }
  static sunrealtype dotProd(N_Vector x, N_Vector y) noexcept {
    const sunrealtype* xd = data(x);
    const sunrealtype* yd = data(y);
    sunrealtype sum = 0.0;
    for (int i = 0; i < N; ++i) sum += xd[i] * yd[i];
    return sum;
  }
  static sunrealtype maxNorm(N_Vector x) noexcept {
    const sunrealtype* xd = data(x);
    sunrealtype max = 0.0;
    for (int i = 0; i < N; ++i)
      if (std::fabs(xd[i]) > max) max = std::fabs(xd[i]);
    return max;
  }
  /// sum (x_i w_i)^2 (N_VWSqrSumLocal_Serial).
  static sunrealtype wSqrSum(N_Vector x, N_Vector w) noexcept {
    const sunrealtype* xd = data(x);
    const sunrealtype* wd = data(w);
    sunrealtype sum = 0.0;
    for (int i = 0; i < N; ++i) {
      const sunrealtype p = xd[i] * wd[i];
      sum += p * p;
    }
    return sum;
  }
  /// sum over id_i > 0 of (x_i w_i)^2 (N_VWSqrSumMaskLocal_Serial).
  static sunrealtype wSqrSumMask(N_Vector x, N_Vector w, N_Vector id) noexcept {
    const sunrealtype* xd = data(x);
    const sunrealtype* wd = data(w);
    const sunrealtype* idd = data(id);
    sunrealtype sum = 0.0;
    for (int i = 0; i < N; ++i) {
      if (idd[i] > 0.0) {
        const sunrealtype p = xd[i] * wd[i];
        sum += p * p;
      }
    }
    return sum;
  }
  static sunrealtype wrmsNorm(N_Vector x, N_Vector w) noexcept {
    return sunRsqrt(wSqrSum(x, w) / static_cast<sunrealtype>(N));
  }
  static sunrealtype wrmsNormMask(N_Vector x, N_Vector w, N_Vector id) noexcept {
    return sunRsqrt(wSqrSumMask(x, w, id) / static_cast<sunrealtype>(N));
  }
  static sunrealtype min(N_Vector x) noexcept {
    const sunrealtype* xd = data(x);
    sunrealtype m = xd[0];
    for (int i = 1; i < N; ++i)
      if (xd[i] < m) m = xd[i];
    return m;
  }
  static sunrealtype wl2Norm(N_Vector x, N_Vector w) noexcept { return sunRsqrt(wSqrSum(x, w)); }
  static sunrealtype l1Norm(N_Vector x) noexcept {
    const sunrealtype* xd = data(x);
    sunrealtype sum = 0.0;
    for (int i = 0; i < N; ++i) sum += std::fabs(xd[i]);
    return sum;
  }
  static void compare(sunrealtype c, N_Vector x, N_Vector z) noexcept {
    const sunrealtype* xd = data(x);
    sunrealtype* zd = data(z);
    for (int i = 0; i < N; ++i) zd[i] = (std::fabs(xd[i]) >= c) ? 1.0 : 0.0;
  }
  /// z_i = 1 / x_i where x_i != 0 (z_i untouched otherwise); false if some x_i == 0.
  static sunbooleantype invTest(N_Vector x, N_Vector z) noexcept {
    const sunrealtype* xd = data(x);
    sunrealtype* zd = data(z);
    sunbooleantype no_zero_found = SUNTRUE;
    for (int i = 0; i < N; ++i) {
      if (xd[i] == 0.0)
        no_zero_found = SUNFALSE;
      else
        zd[i] = 1.0 / xd[i];
    }
    return no_zero_found;
  }

 private:
  /// y <- a x + y (Vaxpy_Serial).
  static void axpy(sunrealtype a, const sunrealtype* xd, sunrealtype* yd) noexcept {
    if (a == 1.0) {
      for (int i = 0; i < N; ++i) yd[i] += xd[i];
      return;
    }
    if (a == -1.0) {
      for (int i = 0; i < N; ++i) yd[i] -= xd[i];
      return;
    }
    for (int i = 0; i < N; ++i) yd[i] += a * xd[i];
  }
};

/// Replaces the operations of `v` (see the file comment); every later N_VClone(v) inherits them.
/// \throws InvalidInputError unless v is a serial N_Vector of length N.
template <int N>
void installVectorKernels(N_Vector v) {
  if (!v || !v->ops) throw InvalidInputError("sundials_kernels: expected an N_Vector, got NULL");
  if (N_VGetVectorID(v) != SUNDIALS_NVEC_SERIAL)
    throw InvalidInputError("sundials_kernels: expected a serial N_Vector (ID " +
                                std::to_string(SUNDIALS_NVEC_SERIAL) + "), got ID " +
                                std::to_string(N_VGetVectorID(v)));
  if (NV_LENGTH_S(v) != N)
    throw InvalidInputError("sundials_kernels: expected an N_Vector of length " +
                                std::to_string(N) + ", got " + std::to_string(NV_LENGTH_S(v)));
  using K = VectorOps<N>;
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = K::linearSum;
  o->nvconst = K::constant;
  o->nvprod = K::prod;
  o->nvdiv = K::div;
  o->nvscale = K::scale;
  o->nvabs = K::abs;
  o->nvinv = K::inv;
  o->nvaddconst = K::addConst;
  o->nvdotprod = K::dotProd;
  o->nvmaxnorm = K::maxNorm;
  o->nvwrmsnorm = K::wrmsNorm;
  o->nvwrmsnormmask = K::wrmsNormMask;
  o->nvmin = K::min;
  o->nvwl2norm = K::wl2Norm;
  o->nvl1norm = K::l1Norm;
  o->nvcompare = K::compare;
  o->nvinvtest = K::invTest;
  o->nvdotprodlocal = K::dotProd;
  o->nvmaxnormlocal = K::maxNorm;
  o->nvminlocal = K::min;
  o->nvl1normlocal = K::l1Norm;
  o->nvinvtestlocal = K::invTest;
  o->nvwsqrsumlocal = K::wSqrSum;
  o->nvwsqrsummasklocal = K::wSqrSumMask;
}

/// Dense N x N SUNMatrix operations (SUNMat*_Dense of SUNDIALS 6.4), column-major, ld = N.
template <int N>
struct MatrixOps {
  static_assert(N > 0, "MatrixOps: N must be positive");

  static bool isSquareN(SUNMatrix A) noexcept {
    return SUNMatGetID(A) == SUNMATRIX_DENSE && SM_ROWS_D(A) == N && SM_COLUMNS_D(A) == N;
  }
  /// B = A; 1 (SUNDIALS' "incompatible") unless B is dense N x N.
  static int copy(SUNMatrix A, SUNMatrix B) noexcept {
    if (!isSquareN(B)) return 1;
    const sunrealtype* a = SM_DATA_D(A);
    sunrealtype* b = SM_DATA_D(B);
    for (int k = 0; k < N * N; ++k) b[k] = a[k];
    return 0;
  }
  /// A = c A + I: each element times c, then the diagonal plus one (the per-element order of
  /// SUNMatScaleAddI_Dense).
  static int scaleAddI(sunrealtype c, SUNMatrix A) noexcept {
    sunrealtype* a = SM_DATA_D(A);
    for (int j = 0; j < N; ++j) {
      sunrealtype* col = a + static_cast<std::ptrdiff_t>(j) * N;
      for (int i = 0; i < N; ++i) col[i] *= c;
      col[j] += 1.0;
    }
    return 0;
  }
  static int zero(SUNMatrix A) noexcept {
    sunrealtype* a = SM_DATA_D(A);
    for (int k = 0; k < N * N; ++k) a[k] = 0.0;
    return 0;
  }
  /// A new N x N dense matrix (SUNMatClone_Dense) with these operations; NULL if out of memory.
  static SUNMatrix clone(SUNMatrix A) noexcept {
    SUNMatrix B = SUNMatClone_Dense(A);
    if (B) setOps(B);
    return B;
  }
  static void setOps(SUNMatrix A) noexcept {
    A->ops->copy = copy;
    A->ops->scaleaddi = scaleAddI;
    A->ops->zero = zero;
    A->ops->clone = clone;
  }
};

/// Replaces copy, scaleaddi, zero and clone of `A` (clones inherit them).
/// \throws InvalidInputError unless A is a dense N x N SUNMatrix.
template <int N>
void installMatrixKernels(SUNMatrix A) {
  if (!A || !A->ops) throw InvalidInputError("sundials_kernels: expected a SUNMatrix, got NULL");
  if (!MatrixOps<N>::isSquareN(A)) {
    const bool dense = SUNMatGetID(A) == SUNMATRIX_DENSE;
    throw InvalidInputError(
        "sundials_kernels: expected a dense " + std::to_string(N) + "x" + std::to_string(N) +
        " SUNMatrix, got " +
        (dense ? "a dense " + std::to_string(SM_ROWS_D(A)) + "x" + std::to_string(SM_COLUMNS_D(A))
               : std::string("matrix ID ") + std::to_string(SUNMatGetID(A))));
  }
  MatrixOps<N>::setOps(A);
}

/// Dense LU with partial pivoting for N x N dense matrices (SUNLinSol_Dense of SUNDIALS 6.4).
template <int N>
struct DenseLu {
  static_assert(N > 0, "DenseLu: N must be positive");

  /// The solver's content: allocated once by create(), freed by free().
  struct Content {
    sunindextype pivots[N] = {};  ///< row interchanges of the last factorisation (denseGETRF's p)
    sunindextype last_flag = 0;   ///< 0, k + 1 for a zero pivot in column k, or a SUNLS_* error
  };
  static Content* content(SUNLinearSolver S) noexcept { return static_cast<Content*>(S->content); }

  static SUNLinearSolver_Type getType(SUNLinearSolver) noexcept { return SUNLINEARSOLVER_DIRECT; }
  static SUNLinearSolver_ID getId(SUNLinearSolver) noexcept { return SUNLINEARSOLVER_CUSTOM; }
  static int initialize(SUNLinearSolver S) noexcept {
    content(S)->last_flag = SUNLS_SUCCESS;
    return SUNLS_SUCCESS;
  }

  /// LU-factors A in place (SUNDlsMat_denseGETRF: pivot = first row of largest |a_ik|).
  static int setup(SUNLinearSolver S, SUNMatrix A) noexcept {
    if (!A || !S) return SUNLS_MEM_NULL;
    Content* c = content(S);
    if (!MatrixOps<N>::isSquareN(A)) {
      c->last_flag = SUNLS_ILL_INPUT;
      return SUNLS_ILL_INPUT;
    }
    sunrealtype* a = SM_DATA_D(A);
    sunindextype* p = c->pivots;
    for (int k = 0; k < N; ++k) {
      sunrealtype* col_k = a + static_cast<std::ptrdiff_t>(k) * N;
      int l = k;
      for (int i = k + 1; i < N; ++i)
        if (std::fabs(col_k[i]) > std::fabs(col_k[l])) l = i;
      p[k] = l;
      if (col_k[l] == 0.0) {  // zero pivot: SUNDIALS returns k + 1 as the flag
        c->last_flag = k + 1;
        return SUNLS_LUFACT_FAIL;
      }
      if (l != k) {
        for (int i = 0; i < N; ++i) {  // swap rows k and l in every column
          const sunrealtype t = a[i * N + l];
          a[i * N + l] = a[i * N + k];
          a[i * N + k] = t;
        }
      }
      const sunrealtype mult = 1.0 / col_k[k];
      for (int i = k + 1; i < N; ++i) col_k[i] *= mult;
      for (int j = k + 1; j < N; ++j) {
        sunrealtype* col_j = a + static_cast<std::ptrdiff_t>(j) * N;
        const sunrealtype a_kj = col_j[k];
        if (a_kj != 0.0)
          for (int i = k + 1; i < N; ++i) col_j[i] -= a_kj * col_k[i];
      }
    }
    c->last_flag = 0;
    return SUNLS_SUCCESS;
  }

  /// x = A^-1 b from the factors of setup() (copy b, then SUNDlsMat_denseGETRS); x may be b.
  static int solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, sunrealtype) noexcept {
    if (!A || !S || !x || !b) return SUNLS_MEM_NULL;
    const sunrealtype* a = SM_DATA_D(A);
    const sunindextype* p = content(S)->pivots;
    sunrealtype y[N];
    const sunrealtype* bd = NV_DATA_S(b);
    for (int i = 0; i < N; ++i) y[i] = bd[i];
    for (int k = 0; k < N; ++k) {  // permute
      const sunindextype pk = p[k];
      if (pk != k) {
        const sunrealtype t = y[k];
        y[k] = y[pk];
        y[pk] = t;
      }
    }
    for (int k = 0; k < N - 1; ++k) {  // L y = b
      const sunrealtype* col_k = a + static_cast<std::ptrdiff_t>(k) * N;
      const sunrealtype yk = y[k];
      for (int i = k + 1; i < N; ++i) y[i] -= col_k[i] * yk;
    }
    for (int k = N - 1; k > 0; --k) {  // U x = y
      const sunrealtype* col_k = a + static_cast<std::ptrdiff_t>(k) * N;
      y[k] /= col_k[k];
      const sunrealtype yk = y[k];
      for (int i = 0; i < k; ++i) y[i] -= col_k[i] * yk;
    }
    y[0] /= a[0];
    sunrealtype* xd = NV_DATA_S(x);
    for (int i = 0; i < N; ++i) xd[i] = y[i];
    content(S)->last_flag = SUNLS_SUCCESS;
    return SUNLS_SUCCESS;
  }

  static sunindextype lastFlag(SUNLinearSolver S) noexcept {
    return S ? content(S)->last_flag : -1;
  }
  static int space(SUNLinearSolver, long* lenrw, long* leniw) noexcept {
    *leniw = 2 + N;  // as SUNLinSolSpace_Dense
    *lenrw = 0;
    return SUNLS_SUCCESS;
  }
  /// Frees the content, the ops table and S (safe for NULL; SUNLinSolFree calls it).
  static int free(SUNLinearSolver S) noexcept {
    if (!S) return SUNLS_SUCCESS;
    delete content(S);
    S->content = nullptr;
    SUNLinSolFreeEmpty(S);
    return SUNLS_SUCCESS;
  }
};

/// A new dense LU linear solver for N x N dense matrices; NULL if out of memory. Release it
/// with SUNLinSolFree().
template <int N>
SUNLinearSolver newDenseLu(SUNContext ctx) noexcept {
  using L = DenseLu<N>;
  using Content = typename L::Content;
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  if (!S) return nullptr;
  Content* c = new (std::nothrow) Content();
  if (!c) {
    SUNLinSolFreeEmpty(S);
    return nullptr;
  }
  S->content = c;
  S->ops->gettype = L::getType;
  S->ops->getid = L::getId;
  S->ops->initialize = L::initialize;
  S->ops->setup = L::setup;
  S->ops->solve = L::solve;
  S->ops->lastflag = L::lastFlag;
  S->ops->space = L::space;
  S->ops->free = L::free;
  return S;
}

}  // namespace acuav::detail::sundials_kernels
