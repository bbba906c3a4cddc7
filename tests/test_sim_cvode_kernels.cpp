// acuav's fixed-size SUNDIALS kernels (integration/sundials_kernels.hpp) against SUNDIALS'
// own (an independent implementation, the stock libsundials 6.4): every vector operation,
// the dense matrix operations and the dense LU give the same bits, and whole CVODE runs of
// the open-loop scenario give the same steps, counters and outputs.
//
// "The same bits" holds when neither side contracts a * b + c into an FMA: the x86-64
// baseline build has no FMA instructions, and Debian's libsundials is built without them. A
// build with FMA (-march=x86-64-v3 defines __FMA__) rounds our kernels differently (the
// library's stay as they are), so there the kernel checks allow kFmaKernelTol on unit-scale
// data and the CVODE runs kFmaRunTol, norm-wise relative at each output time.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "acuav/integration/cvode.hpp"
#include "acuav/integration/cvode_jacobian.hpp"
#include "acuav/io/scenario_json.hpp"

using namespace acuav;
namespace kern = acuav::detail::sundials_kernels;

namespace {
#if defined(__FMA__)
constexpr bool kBitwise = false;
#else
constexpr bool kBitwise = true;
#endif
/// FMA builds only: a few ulps of the operands (entries in [-2, 2]), as absolute error with
/// relative error for larger values.
constexpr double kFmaKernelTol = 1e-12;
/// FMA builds only: ||x_acuav - x_stock|| / ||x_stock|| at every output of the 5 s runs.
constexpr double kFmaRunTol = 1e-9;

/// a and b are the same double (bit for bit), or with FMA within kFmaKernelTol of each other.
bool same(double a, double b) {
  std::uint64_t ua = 0, ub = 0;
  std::memcpy(&ua, &a, sizeof a);
  std::memcpy(&ub, &b, sizeof b);
  if (ua == ub || kBitwise) return ua == ub;
  if (a == b) return true;  // +0 and -0 (an FMA can change the sign of an exact zero)
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::abs(a - b) <= kFmaKernelTol * std::max({1.0, std::abs(a), std::abs(b)});
}

struct ContextGuard {
  SUNContext ctx = nullptr;
  ContextGuard() { REQUIRE(SUNContext_Create(nullptr, &ctx) == 0); }
  ~ContextGuard() { SUNContext_Free(&ctx); }
  ContextGuard(const ContextGuard&) = delete;
  ContextGuard& operator=(const ContextGuard&) = delete;
};

/// Four serial vectors of length kNx (x, y, z, w), owned.
struct VectorSet {
  N_Vector v[4] = {};
  VectorSet(SUNContext ctx, bool kernels) {
    for (auto& e : v) {
      e = N_VNew_Serial(kNx, ctx);
      REQUIRE(e);
      if (kernels) kern::installVectorKernels<kNx>(e);
    }
  }
  ~VectorSet() {
    for (auto& e : v) N_VDestroy(e);
  }
  VectorSet(const VectorSet&) = delete;
  VectorSet& operator=(const VectorSet&) = delete;
  void fill(const std::vector<double>& d) {
    for (int k = 0; k < 4; ++k) std::memcpy(NV_DATA_S(v[k]), d.data() + k * kNx, kNx * sizeof(double));
  }
};

/// Random entries in [-2, 2] with a few exact zeros and +-1; the fourth vector (weights, mask)
/// is positive except for a few entries <= 0.
std::vector<double> randomData(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::vector<double> d(4 * kNx);
  for (double& e : d) e = u(rng);
  d[3] = 0.0;
  d[kNx + 5] = 0.0;
  d[2 * kNx + 7] = 1.0;
  d[11] = -1.0;
  for (int i = 0; i < kNx; ++i) d[3 * kNx + i] = std::abs(d[3 * kNx + i]) + 0.1;
  d[3 * kNx + 2] = 0.0;
  d[3 * kNx + 9] = -0.5;
  return d;
}

using VectorOp = std::function<double(N_Vector* v)>;  // x = v[0], y = v[1], z = v[2], w = v[3]

/// Runs `op` on stock vectors and on kernel vectors holding the same data; both the return
/// value and all four vectors afterwards must agree.
void checkOp(const std::string& name, const VectorOp& op, SUNContext ctx, std::mt19937_64& rng) {
  VectorSet stock(ctx, false), fast(ctx, true);
  for (int trial = 0; trial < 4; ++trial) {
    const std::vector<double> d = randomData(rng);
    stock.fill(d);
    fast.fill(d);
    const double r_stock = op(stock.v), r_fast = op(fast.v);
    INFO(name << ", trial " << trial);
    CHECK(same(r_fast, r_stock));
    for (int k = 0; k < 4; ++k)
      for (int i = 0; i < kNx; ++i) {
        INFO("vector " << k << ", entry " << i);
        REQUIRE(same(NV_DATA_S(fast.v[k])[i], NV_DATA_S(stock.v[k])[i]));
      }
  }
}

/// A random 20x20 matrix, entries in [-1, 1] (not diagonally dominant: the LU pivots).
std::vector<double> randomMatrix(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> a(kNx * kNx);
  for (double& e : a) e = u(rng);
  return a;
}

/// SUNLinSol_Dense (stock) and newDenseLu (ours) on two copies of one matrix.
struct LuPair {
  SUNMatrix A_stock, A_fast;
  N_Vector y;
  SUNLinearSolver stock, fast;
  explicit LuPair(SUNContext ctx) {
    A_stock = SUNDenseMatrix(kNx, kNx, ctx);
    A_fast = SUNDenseMatrix(kNx, kNx, ctx);
    y = N_VNew_Serial(kNx, ctx);
    stock = SUNLinSol_Dense(y, A_stock, ctx);
    fast = kern::newDenseLu<kNx>(ctx);
    REQUIRE((A_stock && A_fast && y && stock && fast));
    REQUIRE(SUNLinSolInitialize(stock) == SUNLS_SUCCESS);
    REQUIRE(SUNLinSolInitialize(fast) == SUNLS_SUCCESS);
  }
  ~LuPair() {
    SUNLinSolFree(fast);
    SUNLinSolFree(stock);
    N_VDestroy(y);
    SUNMatDestroy(A_fast);
    SUNMatDestroy(A_stock);
  }
  LuPair(const LuPair&) = delete;
  LuPair& operator=(const LuPair&) = delete;
  void load(const std::vector<double>& a) {
    std::memcpy(SUNDenseMatrix_Data(A_stock), a.data(), a.size() * sizeof(double));
    std::memcpy(SUNDenseMatrix_Data(A_fast), a.data(), a.size() * sizeof(double));
  }
  /// Both setups; their returns, last flags, factors and pivots must agree.
  int setup() {
    const int r_stock = SUNLinSolSetup(stock, A_stock), r_fast = SUNLinSolSetup(fast, A_fast);
    CHECK(r_fast == r_stock);
    CHECK(SUNLinSolLastFlag(fast) == SUNLinSolLastFlag(stock));
    const auto* piv_stock = static_cast<SUNLinearSolverContent_Dense>(stock->content)->pivots;
    const auto* piv_fast = kern::DenseLu<kNx>::content(fast)->pivots;
    const sunindextype n_piv = r_stock == SUNLS_SUCCESS ? kNx : SUNLinSolLastFlag(stock);
    for (sunindextype k = 0; k < n_piv; ++k) CHECK(piv_fast[k] == piv_stock[k]);
    const double* a_s = SUNDenseMatrix_Data(A_stock);
    const double* a_f = SUNDenseMatrix_Data(A_fast);
    for (int k = 0; k < kNx * kNx; ++k) {
      INFO("factor entry " << k);
      REQUIRE(same(a_f[k], a_s[k]));
    }
    return r_stock;
  }
  int swaps() const {
    const auto* piv = static_cast<SUNLinearSolverContent_Dense>(stock->content)->pivots;
    int n = 0;
    for (int k = 0; k < kNx; ++k) n += piv[k] != k;
    return n;
  }
};

/// The open-loop scenario (examples/scenarios/open_loop.json) to 5 s at rtol 1e-8, set up as
/// benchmarks/bench_common.hpp does (the file's atol, breakpoints and events).
struct OpenLoopRun {
  Trajectory traj;
  IntegrationResult res;
  OpenLoopRun(CvodeMethod method, CvodeJacobian jac, CvodeNonlinearSolver nls, bool kernels) {
    io::Scenario s =
        io::loadScenario(std::string(ACUAV_SOURCE_DIR) + "/examples/scenarios/open_loop.json");
    CvodeOptions o;
    o.method = method;
    o.rtol = 1e-8;
    o.atol = s.integrator.atol;
    o.max_steps = s.integrator.max_steps;
    o.jacobian = jac;
    o.nonlinear_solver = nls;
    o.optimized_kernels = kernels;
    CvodeIntegrator<io::TorqueSchedule> sim(s.model, s.torques, o);
    if (jac == CvodeJacobian::kExact) useExactJacobian(sim);
    sim.setBreakpoints(s.torques.breakpoints());
    sim.setEvents(s.events.build());
    res = sim.integrate(s.t0, s.x0(), outputTimes(s.t0, 5.0, s.dt_out), traj);
  }
};
}  // namespace

TEST_CASE("CVODE open loop 5 s: optimized kernels give the same run as SUNDIALS' own kernels",
          "[cvode][kernels]") {
  struct Setting {
    const char* name;
    CvodeMethod method;
    CvodeJacobian jac;
    CvodeNonlinearSolver nls;
  };
  const Setting setting = GENERATE(
      Setting{"bdf-dq", CvodeMethod::kBdf, CvodeJacobian::kDifferenceQuotient, CvodeNonlinearSolver::kNewton},
      Setting{"bdf-exact", CvodeMethod::kBdf, CvodeJacobian::kExact, CvodeNonlinearSolver::kNewton},
      Setting{"adams-dq", CvodeMethod::kAdams, CvodeJacobian::kDifferenceQuotient, CvodeNonlinearSolver::kNewton},
      Setting{"adams-fixedpoint", CvodeMethod::kAdams, CvodeJacobian::kDifferenceQuotient,
              CvodeNonlinearSolver::kFixedPoint});
  INFO(setting.name << (kBitwise ? " (bitwise)" : " (FMA build: to kFmaRunTol)"));
  const OpenLoopRun stock(setting.method, setting.jac, setting.nls, false);
  const OpenLoopRun fast(setting.method, setting.jac, setting.nls, true);

  REQUIRE(stock.res.stats.steps > 100);
  if (kBitwise) {  // the counters only match when the rounding does
    const IntegratorStats &a = fast.res.stats, &b = stock.res.stats;
    CHECK(a.steps == b.steps);
    CHECK(a.rhs_evals == b.rhs_evals);
    CHECK(a.rhs_evals_jacobian == b.rhs_evals_jacobian);
    CHECK(a.error_test_failures == b.error_test_failures);
    CHECK(a.jacobian_evals == b.jacobian_evals);
    CHECK(a.nonlinear_iterations == b.nonlinear_iterations);
    CHECK(a.nonlinear_conv_failures == b.nonlinear_conv_failures);
    CHECK(a.root_evals == b.root_evals);
    CHECK(a.restarts == b.restarts);
    CHECK(same(a.last_step, b.last_step));
  }
  CHECK(fast.res.event.has_value() == stock.res.event.has_value());
  REQUIRE(fast.traj.size() == stock.traj.size());
  REQUIRE(stock.traj.size() == 501);
  double worst = 0;  // norm-wise relative difference, the largest over the outputs
  for (std::size_t k = 0; k < stock.traj.size(); ++k) {
    REQUIRE(fast.traj.t[k] == stock.traj.t[k]);
    if (kBitwise) {
      for (int i = 0; i < kNx; ++i) {
        INFO("t = " << stock.traj.t[k] << ", x[" << i << "]");
        REQUIRE(same(fast.traj.x[k][i], stock.traj.x[k][i]));
      }
    }
    worst = std::max(worst, (fast.traj.x[k] - stock.traj.x[k]).norm() / stock.traj.x[k].norm());
  }
  if (kBitwise) {
    CHECK(worst == 0.0);
  } else {
    WARN(setting.name << ": FMA build, largest relative difference " << worst);
    CHECK(worst <= kFmaRunTol);
  }
}

TEST_CASE("Dense LU kernel vs SUNLinSol_Dense: same factors, pivots, flags and solutions",
          "[cvode][kernels]") {
  ContextGuard c;
  std::mt19937_64 rng(20261213);
  LuPair lu(c.ctx);

  SECTION("a random nonsingular matrix (with row interchanges)") {
    for (int trial = 0; trial < 3; ++trial) {
      lu.load(randomMatrix(rng));
      REQUIRE(lu.setup() == SUNLS_SUCCESS);
      CHECK(lu.swaps() > 0);
      N_Vector b = N_VNew_Serial(kNx, c.ctx), xs = N_VNew_Serial(kNx, c.ctx), xf = N_VNew_Serial(kNx, c.ctx);
      std::uniform_real_distribution<double> u(-3.0, 3.0);
      for (int i = 0; i < kNx; ++i) NV_DATA_S(b)[i] = u(rng);
      CHECK(SUNLinSolSolve(lu.stock, lu.A_stock, xs, b, 0.0) == SUNLS_SUCCESS);
      CHECK(SUNLinSolSolve(lu.fast, lu.A_fast, xf, b, 0.0) == SUNLS_SUCCESS);
      CHECK(SUNLinSolLastFlag(lu.fast) == SUNLinSolLastFlag(lu.stock));
      for (int i = 0; i < kNx; ++i) REQUIRE(same(NV_DATA_S(xf)[i], NV_DATA_S(xs)[i]));
      // In place (x == b), as CVODE calls it.
      N_VScale(1.0, b, xs);
      N_VScale(1.0, b, xf);
      CHECK(SUNLinSolSolve(lu.stock, lu.A_stock, xs, xs, 0.0) == SUNLS_SUCCESS);
      CHECK(SUNLinSolSolve(lu.fast, lu.A_fast, xf, xf, 0.0) == SUNLS_SUCCESS);
      for (int i = 0; i < kNx; ++i) REQUIRE(same(NV_DATA_S(xf)[i], NV_DATA_S(xs)[i]));
      N_VDestroy(xf);
      N_VDestroy(xs);
      N_VDestroy(b);
    }
  }
  SECTION("a zero column (singular): SUNLS_LUFACT_FAIL with last flag k + 1, as SUNDIALS") {
    std::vector<double> a = randomMatrix(rng);
    for (int i = 0; i < kNx; ++i) a[7 * kNx + i] = 0.0;
    lu.load(a);
    CHECK(lu.setup() == SUNLS_LUFACT_FAIL);
    CHECK(SUNLinSolLastFlag(lu.stock) == 8);
    CHECK(SUNLinSolLastFlag(lu.fast) == 8);
  }
  SECTION("a zero row (singular, found at the last column)") {
    std::vector<double> a = randomMatrix(rng);
    for (int j = 0; j < kNx; ++j) a[j * kNx + 4] = 0.0;
    lu.load(a);
    CHECK(lu.setup() == SUNLS_LUFACT_FAIL);
    CHECK(SUNLinSolLastFlag(lu.fast) == SUNLinSolLastFlag(lu.stock));
    CHECK(SUNLinSolLastFlag(lu.fast) == kNx);
  }
}

TEST_CASE("Dense matrix kernels vs SUNMat*_Dense: copy, scale-add-identity, zero, clone",
          "[cvode][kernels]") {
  ContextGuard c;
  std::mt19937_64 rng(7);
  SUNMatrix As = SUNDenseMatrix(kNx, kNx, c.ctx), Af = SUNDenseMatrix(kNx, kNx, c.ctx);
  REQUIRE((As && Af));
  kern::installMatrixKernels<kNx>(Af);
  SUNMatrix Bs = SUNMatClone(As), Bf = SUNMatClone(Af);  // Bf inherits the kernels
  REQUIRE((Bs && Bf));
  CHECK(Bf->ops->scaleaddi == Af->ops->scaleaddi);
  CHECK(SUNDenseMatrix_Rows(Bf) == kNx);
  const std::vector<double> a = randomMatrix(rng);
  std::memcpy(SUNDenseMatrix_Data(As), a.data(), a.size() * sizeof(double));
  std::memcpy(SUNDenseMatrix_Data(Af), a.data(), a.size() * sizeof(double));
  auto equal = [&](SUNMatrix x, SUNMatrix y) {
    for (int k = 0; k < kNx * kNx; ++k)
      if (!same(SUNDenseMatrix_Data(x)[k], SUNDenseMatrix_Data(y)[k])) return false;
    return true;
  };
  CHECK(SUNMatCopy(As, Bs) == 0);
  CHECK(SUNMatCopy(Af, Bf) == 0);
  CHECK(equal(Bf, Bs));
  for (const double gamma : {-0.37, 1.0, -1.0, 0.0}) {
    CHECK(SUNMatScaleAddI(gamma, Bs) == 0);
    CHECK(SUNMatScaleAddI(gamma, Bf) == 0);
    CHECK(equal(Bf, Bs));
  }
  CHECK(SUNMatZero(Bf) == 0);
  CHECK(SUNMatZero(Bs) == 0);
  CHECK(equal(Bf, Bs));
  SUNMatDestroy(Bf);
  SUNMatDestroy(Bs);
  SUNMatDestroy(Af);
  SUNMatDestroy(As);
}

TEST_CASE("Vector kernels vs N_V*_Serial: every operation, special constants and aliasing",
          "[cvode][kernels]") {
  ContextGuard c;
  std::mt19937_64 rng(42);
  // N_VLinearSum's special cases: 1, -1, a == b, a == -b, a generic, with z apart, z == x, z == y.
  const double pairs[][2] = {{1, 1},     {1, -1},    {-1, 1},   {1, 0.3},   {0.3, 1},  {-1, 0.7},
                             {0.7, -1},  {-1, -1},   {0.4, 0.4}, {0.4, -0.4}, {0.3, 0.9}, {0, 0.5},
                             {0.5, 0},   {0, 0},     {2.5, -0.25}};
  for (const auto& p : pairs) {
    const double a = p[0], b = p[1];
    const std::string ab = "(" + std::to_string(a) + ", " + std::to_string(b) + ")";
    checkOp("linearsum z apart " + ab, [=](N_Vector* v) { N_VLinearSum(a, v[0], b, v[1], v[2]); return 0.0; }, c.ctx, rng);
    checkOp("linearsum z == x " + ab, [=](N_Vector* v) { N_VLinearSum(a, v[0], b, v[1], v[0]); return 0.0; }, c.ctx, rng);
    checkOp("linearsum z == y " + ab, [=](N_Vector* v) { N_VLinearSum(a, v[0], b, v[1], v[1]); return 0.0; }, c.ctx, rng);
    checkOp("linearsum x == y " + ab, [=](N_Vector* v) { N_VLinearSum(a, v[0], b, v[0], v[2]); return 0.0; }, c.ctx, rng);
  }
  for (const double s : {1.0, -1.0, 0.37, 0.0}) {
    const std::string cs = std::to_string(s);
    checkOp("scale " + cs, [=](N_Vector* v) { N_VScale(s, v[0], v[2]); return 0.0; }, c.ctx, rng);
    checkOp("scale in place " + cs, [=](N_Vector* v) { N_VScale(s, v[0], v[0]); return 0.0; }, c.ctx, rng);
    checkOp("const " + cs, [=](N_Vector* v) { N_VConst(s, v[2]); return 0.0; }, c.ctx, rng);
    checkOp("addconst " + cs, [=](N_Vector* v) { N_VAddConst(v[0], s, v[2]); return 0.0; }, c.ctx, rng);
    checkOp("addconst in place " + cs, [=](N_Vector* v) { N_VAddConst(v[0], s, v[0]); return 0.0; }, c.ctx, rng);
    checkOp("compare " + cs, [=](N_Vector* v) { N_VCompare(std::abs(s), v[0], v[2]); return 0.0; }, c.ctx, rng);
  }
  checkOp("prod", [](N_Vector* v) { N_VProd(v[0], v[1], v[2]); return 0.0; }, c.ctx, rng);
  checkOp("prod z == x", [](N_Vector* v) { N_VProd(v[0], v[1], v[0]); return 0.0; }, c.ctx, rng);
  checkOp("div", [](N_Vector* v) { N_VDiv(v[0], v[3], v[2]); return 0.0; }, c.ctx, rng);
  checkOp("div z == y", [](N_Vector* v) { N_VDiv(v[0], v[3], v[3]); return 0.0; }, c.ctx, rng);
  checkOp("abs", [](N_Vector* v) { N_VAbs(v[0], v[2]); return 0.0; }, c.ctx, rng);
  checkOp("abs in place", [](N_Vector* v) { N_VAbs(v[0], v[0]); return 0.0; }, c.ctx, rng);
  checkOp("inv", [](N_Vector* v) { N_VInv(v[3], v[2]); return 0.0; }, c.ctx, rng);
  checkOp("inv in place", [](N_Vector* v) { N_VInv(v[1], v[1]); return 0.0; }, c.ctx, rng);
  checkOp("invtest", [](N_Vector* v) { return double(N_VInvTest(v[0], v[2])); }, c.ctx, rng);
  checkOp("invtest no zero", [](N_Vector* v) { N_VAddConst(v[3], 1.0, v[3]); return double(N_VInvTest(v[3], v[2])); }, c.ctx, rng);
  checkOp("dotprod", [](N_Vector* v) { return N_VDotProd(v[0], v[1]); }, c.ctx, rng);
  checkOp("dotprod x == y", [](N_Vector* v) { return N_VDotProd(v[0], v[0]); }, c.ctx, rng);
  checkOp("maxnorm", [](N_Vector* v) { return N_VMaxNorm(v[0]); }, c.ctx, rng);
  checkOp("min", [](N_Vector* v) { return N_VMin(v[0]); }, c.ctx, rng);
  checkOp("wrmsnorm", [](N_Vector* v) { return N_VWrmsNorm(v[0], v[3]); }, c.ctx, rng);
  checkOp("wrmsnormmask", [](N_Vector* v) { return N_VWrmsNormMask(v[0], v[3], v[1]); }, c.ctx, rng);
  checkOp("wl2norm", [](N_Vector* v) { return N_VWL2Norm(v[0], v[3]); }, c.ctx, rng);
  checkOp("l1norm", [](N_Vector* v) { return N_VL1Norm(v[0]); }, c.ctx, rng);
  checkOp("wsqrsumlocal", [](N_Vector* v) { return N_VWSqrSumLocal(v[0], v[3]); }, c.ctx, rng);
  checkOp("wsqrsummasklocal", [](N_Vector* v) { return N_VWSqrSumMaskLocal(v[0], v[3], v[1]); }, c.ctx, rng);
  checkOp("dotprodlocal", [](N_Vector* v) { return N_VDotProdLocal(v[0], v[1]); }, c.ctx, rng);
  checkOp("maxnormlocal", [](N_Vector* v) { return N_VMaxNormLocal(v[0]); }, c.ctx, rng);
  checkOp("minlocal", [](N_Vector* v) { return N_VMinLocal(v[0]); }, c.ctx, rng);
  checkOp("l1normlocal", [](N_Vector* v) { return N_VL1NormLocal(v[0]); }, c.ctx, rng);
  // The generic fallbacks CVODE uses (fused ops are NULL in both): N_VLinearCombination,
  // N_VScaleAddMulti.
  checkOp("linearcombination (fallback)", [](N_Vector* v) {
    double cs[3] = {0.5, -1.0, 1.0};
    N_Vector X[3] = {v[0], v[1], v[3]};
    N_VLinearCombination(3, cs, X, v[2]);
    return 0.0;
  }, c.ctx, rng);
  checkOp("scaleaddmulti (fallback)", [](N_Vector* v) {
    double as[2] = {0.25, -1.0};
    N_Vector Y[2] = {v[1], v[2]};
    N_VScaleAddMulti(2, as, v[0], Y, Y);
    return 0.0;
  }, c.ctx, rng);
}

TEST_CASE("Kernel installation checks the length and the matrix shape, the LU frees cleanly",
          "[cvode][kernels]") {
  ContextGuard c;
  N_Vector v7 = N_VNew_Serial(7, c.ctx);
  CHECK_THROWS_AS(kern::installVectorKernels<kNx>(v7), acuav::InvalidInputError);
  N_VDestroy(v7);
  SUNMatrix m = SUNDenseMatrix(kNx, kNx - 1, c.ctx);
  CHECK_THROWS_AS(kern::installMatrixKernels<kNx>(m), acuav::InvalidInputError);
  SUNMatDestroy(m);
  SUNLinearSolver ls = kern::newDenseLu<kNx>(c.ctx);
  REQUIRE(ls);
  CHECK(SUNLinSolGetType(ls) == SUNLINEARSOLVER_DIRECT);
  CHECK(SUNLinSolFree(ls) == SUNLS_SUCCESS);  // content, ops and object (LeakSanitizer)
  CHECK(CvodeOptions{}.optimized_kernels);
}
