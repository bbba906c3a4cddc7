// The Monte-Carlo sampler of `acuav sweep --sample` (include/acuav/scenario/sampling.hpp).
// References, per test:
//  - Philox4x32-10: the known-answer vectors of Random123 (tests/kat_vectors, the three
//    "philox4x32 10" lines: counter, key -> output);
//  - the normal quantile: the identity Phi(Phi^-1(p)) = p with Phi from std::erfc, the
//    symmetry Phi^-1(1 - p) = -Phi^-1(p), and the tabulated 97.5 % point 1.959963984540054;
//  - every distribution: the Kolmogorov-Smirnov distance of 20000 draws to the closed-form CDF
//    below the 0.1 % critical value, and the sample mean and variance against the closed-form
//    moments (the truncated normal's moments also against a Simpson quadrature of its density);
//  - truncation: every draw, and the inverse CDF at the extreme uniforms, inside [a, b];
//  - reproducibility: a draw is a function of (seed, index, stream) only;
//  - bad specs: one-line messages that name the spec.
// The draws come from fixed seeds, so each check is deterministic; each fails for a wrong
// transform (e.g. sigma^2 for sigma, a shifted bound, a swapped tail).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "acuav/scenario/sampling.hpp"

namespace {

using acuav::sampling::Distribution;
using acuav::sampling::parseDistribution;
using Catch::Matchers::Contains;

constexpr std::size_t kDraws = 20000;
/// Kolmogorov-Smirnov critical value at the 0.1 % level, sqrt(-ln(0.0005) / 2) / sqrt(n).
const double kKsCritical = std::sqrt(-std::log(0.0005) / 2.0) / std::sqrt(static_cast<double>(kDraws));
constexpr double kMeanSe = 5.0;  ///< sample mean within 5 standard errors of the closed form

std::vector<double> draws(const Distribution& d, std::uint64_t seed, std::uint32_t stream = 0) {
  std::vector<double> x(kDraws);
  for (std::size_t i = 0; i < kDraws; ++i) x[i] = acuav::sampling::draw(d, seed, i, stream);
  return x;
}

/// sup_x |F_n(x) - F(x)| of the sample against the CDF.
template <typename Cdf>
double ksDistance(std::vector<double> x, Cdf cdf) {
  std::sort(x.begin(), x.end());
  const double n = static_cast<double>(x.size());
  double d = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double f = cdf(x[i]);
    d = std::max({d, f - static_cast<double>(i) / n, static_cast<double>(i + 1) / n - f});
  }
  return d;
}

double mean(const std::vector<double>& x) {
  double s = 0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}

double variance(const std::vector<double>& x) {
  const double m = mean(x);
  double s = 0;
  for (double v : x) s += (v - m) * (v - m);
  return s / static_cast<double>(x.size() - 1);
}

/// The KS distance and the two moments of 20000 draws of `spec` against its closed forms.
/// `var_rel`: relative tolerance of the sample variance (its standard error is about
/// sqrt((kurtosis - 1) / n) relative: 1 % for a normal at n = 20000).
void checkAgainstClosedForms(const std::string& spec, std::uint64_t seed, double var_rel) {
  INFO(spec << ", seed " << seed);
  const Distribution d = parseDistribution(spec);
  const std::vector<double> x = draws(d, seed);
  CHECK(ksDistance(x, [&](double v) { return d.cdf(v); }) < kKsCritical);
  CHECK(std::abs(mean(x) - d.mean()) < kMeanSe * std::sqrt(d.variance() / static_cast<double>(kDraws)));
  CHECK(variance(x) == Approx(d.variance()).epsilon(var_rel));
}

}  // namespace

TEST_CASE("Philox4x32-10 reproduces Random123's known-answer vectors") {
  using acuav::sampling::philox4x32_10;
  using C = acuav::sampling::PhiloxCounter;
  CHECK(philox4x32_10({0, 0, 0, 0}, {0, 0}) == C{0x6627e8d5, 0xe169c58d, 0xbc57ac4c, 0x9b00dbd8});
  CHECK(philox4x32_10({0xffffffff, 0xffffffff, 0xffffffff, 0xffffffff}, {0xffffffff, 0xffffffff}) ==
        C{0x408f276d, 0x41c83b0e, 0xa20bc7c6, 0x6d5451fd});
  CHECK(philox4x32_10({0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344}, {0xa4093822, 0x299f31d0}) ==
        C{0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1});
}

TEST_CASE("uniform01: inside (0, 1), uniform by KS, streams and neighbouring indices uncorrelated") {
  using acuav::sampling::uniform01;
  std::vector<double> u0(kDraws), u1(kDraws);
  for (std::size_t i = 0; i < kDraws; ++i) {
    u0[i] = uniform01(42, i, 0);
    u1[i] = uniform01(42, i, 1);
    REQUIRE(u0[i] > 0.0);
    REQUIRE(u0[i] < 1.0);
  }
  CHECK(ksDistance(u0, [](double v) { return v; }) < kKsCritical);
  CHECK(ksDistance(u1, [](double v) { return v; }) < kKsCritical);
  // Pearson correlation of independent uniforms: standard error 1 / sqrt(n); bound 5 of them.
  auto corr = [](const std::vector<double>& a, std::size_t off_a, const std::vector<double>& b, std::size_t off_b) {
    const std::size_t n = a.size() - std::max(off_a, off_b);
    double sa = 0, sb = 0, sab = 0, saa = 0, sbb = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double x = a[i + off_a], y = b[i + off_b];
      sa += x, sb += y, sab += x * y, saa += x * x, sbb += y * y;
    }
    const double m = static_cast<double>(n);
    return (sab - sa * sb / m) / std::sqrt((saa - sa * sa / m) * (sbb - sb * sb / m));
  };
  const double bound = 5.0 / std::sqrt(static_cast<double>(kDraws));
  CHECK(std::abs(corr(u0, 0, u1, 0)) < bound);  // two parameters of one run
  CHECK(std::abs(corr(u0, 0, u0, 1)) < bound);  // run i and run i + 1
}

TEST_CASE("normalQuantile: Phi(Phi^-1(p)) = p from 1e-300 to 1 - 1e-16, symmetric, tabulated 97.5 % point") {
  using acuav::sampling::normalCdf;
  using acuav::sampling::normalQuantile;
  // AS 241 is accurate to about 1e-16 relative in x; through Phi that is |x| phi(x) / Phi(x)
  // times larger in p (up to ~x^2 in the tail, x ~ 37 at 1e-300), hence 1e-13 * max(1, x^2).
  constexpr double kRel = 1e-13;
  for (double p = 1e-300; p < 0.5; p *= 3.7) {
    const double x = normalQuantile(p);
    INFO("p = " << p << ", x = " << x);
    CHECK(std::abs(normalCdf(x) - p) <= kRel * std::max(1.0, x * x) * p);
  }
  for (double p = 0.0125; p < 1.0; p += 0.0125) {  // the central region and both sides of |q| = 0.425
    INFO("p = " << p);
    CHECK(normalCdf(normalQuantile(p)) == Approx(p).epsilon(kRel));
  }
  CHECK(normalQuantile(0.5) == 0.0);
  for (double p : {0.25, 0.125, 0.0625, 0.03125, 1.0 / 1024})  // 1 - p exact in binary
    CHECK(normalQuantile(1.0 - p) == Approx(-normalQuantile(p)).epsilon(1e-15));
  CHECK(normalQuantile(0.975) == Approx(1.959963984540054).epsilon(1e-15));
  CHECK(std::isnan(normalQuantile(0.0)));
  CHECK(std::isnan(normalQuantile(1.0)));
}

TEST_CASE("normal, uniform, lognormal: 20000 draws match the closed-form CDF (KS) and moments") {
  checkAgainstClosedForms("normal(1.5,0.2)", 1, 0.05);
  checkAgainstClosedForms("normal(-3,7)", 2, 0.05);
  checkAgainstClosedForms("uniform(0.9,1.1)", 3, 0.03);   // kurtosis 1.8: 0.6 % standard error
  checkAgainstClosedForms("uniform(-1e-3,2e-3)", 4, 0.03);
  checkAgainstClosedForms("lognormal(0,0.1)", 5, 0.05);
  checkAgainstClosedForms("lognormal(-2,0.5)", 6, 0.12);  // kurtosis ~ 8.9 at sigma 0.5: 2 %
}

TEST_CASE("truncnormal: moments by quadrature, draws by KS, every draw inside [a, b]") {
  // Closed-form mean and variance against a Simpson quadrature of the truncated density.
  for (const char* spec : {"truncnormal(0,1,-1,2)", "truncnormal(1,0.1,1.05,1.3)", "truncnormal(0,1,2.5,9)",
                           "truncnormal(5,2,-20,4)"}) {
    INFO(spec);
    const Distribution d = parseDistribution(spec);
    const int n = 20000;  // even
    const double a = d.p[2], b = d.p[3], h = (b - a) / n;
    double m0 = 0, m1 = 0, m2 = 0;
    for (int k = 0; k <= n; ++k) {
      const double x = a + h * k, w = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
      const double f = acuav::sampling::normalPdf((x - d.p[0]) / d.p[1]) / d.p[1];
      m0 += w * f, m1 += w * f * x, m2 += w * f * x * x;
    }
    m0 *= h / 3, m1 *= h / 3, m2 *= h / 3;
    CHECK(d.mass() == Approx(m0).epsilon(1e-10));
    CHECK(d.mean() == Approx(m1 / m0).epsilon(1e-10));
    CHECK(d.variance() == Approx(m2 / m0 - (m1 / m0) * (m1 / m0)).epsilon(1e-8));
  }
  checkAgainstClosedForms("truncnormal(0,1,-1,2)", 7, 0.05);
  checkAgainstClosedForms("truncnormal(1,0.1,1.05,1.3)", 8, 0.05);  // one-sided: all above the mean
  checkAgainstClosedForms("truncnormal(0,1,8,9)", 9, 0.05);         // far upper tail (the Q branch)
  checkAgainstClosedForms("truncnormal(0,1,-9,-8)", 10, 0.05);      // far lower tail

  for (const char* spec : {"truncnormal(0,1,-1,2)", "truncnormal(0,1,8,9)", "truncnormal(0,1,-9,-8)",
                           "truncnormal(0,1,-0.001,0.001)", "truncnormal(3,1e-3,2.99,3.0005)"}) {
    INFO(spec);
    const Distribution d = parseDistribution(spec);
    for (double v : draws(d, 11)) {
      REQUIRE(v >= d.p[2]);
      REQUIRE(v <= d.p[3]);
    }
    for (double u : {0.5 * 0x1p-53, 1e-12, 1.0 - 1e-12, 1.0 - 0.5 * 0x1p-53}) {
      CHECK(d.quantile(u) >= d.p[2]);
      CHECK(d.quantile(u) <= d.p[3]);
    }
  }
}

TEST_CASE("a draw depends only on (seed, index, stream)") {
  const Distribution d = parseDistribution("normal(0,1)");
  std::vector<double> forward(100), backward(100);
  for (std::size_t i = 0; i < 100; ++i) forward[i] = acuav::sampling::draw(d, 7, i, 2);
  for (std::size_t i = 100; i-- > 0;) backward[i] = acuav::sampling::draw(d, 7, i, 2);
  CHECK(forward == backward);
  std::size_t same_seed8 = 0, same_stream3 = 0;
  for (std::size_t i = 0; i < 100; ++i) {
    same_seed8 += acuav::sampling::draw(d, 8, i, 2) == forward[i];
    same_stream3 += acuav::sampling::draw(d, 7, i, 3) == forward[i];
  }
  CHECK(same_seed8 == 0);
  CHECK(same_stream3 == 0);
  // Indices above 2^32 reach the counter's second word.
  CHECK(acuav::sampling::uniform01(7, std::uint64_t{1} << 32, 0) != acuav::sampling::uniform01(7, 0, 0));
}

TEST_CASE("SamplePlan: parameter k of sample s is draw(dist_k, seed, s, k), appending one keeps the others") {
  using acuav::sampling::SamplePlan;
  SamplePlan plan{{{"params.m1", parseDistribution("uniform(0.9,1.1)")},
                   {"controller.params.m1", parseDistribution("normal(1,0.05)")}},
                  99, 50};
  SamplePlan longer = plan;
  longer.params.push_back({"params.Iz1", parseDistribution("lognormal(0,0.1)")});
  for (std::size_t s = 0; s < plan.samples; ++s) {
    const std::vector<double> v = plan.point(s), w = longer.point(s);
    REQUIRE(v.size() == 2);
    CHECK(v[0] == acuav::sampling::draw(plan.params[0].dist, 99, s, 0));
    CHECK(v[1] == acuav::sampling::draw(plan.params[1].dist, 99, s, 1));
    CHECK(w[0] == v[0]);
    CHECK(w[1] == v[1]);
    CHECK(w[2] == acuav::sampling::draw(longer.params[2].dist, 99, s, 2));
  }
}

TEST_CASE("parseDistribution: canonical text, bad specs rejected with a message naming the spec") {
  CHECK(parseDistribution(" uniform( 0.9 , 1.1 ) ").text == "uniform(0.9,1.1)");
  CHECK(parseDistribution("normal(+1e-3,2E-4)").text == "normal(0.001,2e-4)");
  CHECK(parseDistribution("uniform(-1.5e-20,3e21)").text == "uniform(-1.5e-20,3e21)");
  CHECK(parseDistribution("truncnormal(0,1,-2,2)").text == "truncnormal(0,1,-2,2)");
  CHECK(parseDistribution("lognormal(0,0.25)").kind == acuav::sampling::DistributionKind::kLognormal);

  auto bad = [](const std::string& spec, const std::string& part) {
    INFO(spec);
    CHECK_THROWS_AS(parseDistribution(spec), acuav::InvalidInputError);
    CHECK_THROWS_WITH(parseDistribution(spec), Contains("distribution '" + spec + "': ") && Contains(part));
  };
  bad("gauss(0,1)", "unknown distribution 'gauss'");
  bad("normal 0 1", "expected normal(mu,sigma), uniform(a,b)");
  bad("normal(0,1", "expected normal(mu,sigma)");
  bad("normal(1)", "expected normal(mu,sigma) (2 numbers), got 1 number");
  bad("uniform(1,2,3)", "expected uniform(a,b) (2 numbers), got 3 numbers");
  bad("normal(1,0)", "sigma must be > 0, got 0");
  bad("normal(1,-2)", "sigma must be > 0, got -2");
  bad("lognormal(0,0)", "sigma must be > 0, got 0");
  bad("uniform(2,1)", "expected a < b, got 2 and 1");
  bad("uniform(1,1)", "expected a < b, got 1 and 1");
  bad("truncnormal(0,1,2,-2)", "expected a < b, got 2 and -2");
  bad("normal(0,abc)", "sigma of normal(mu,sigma): expected a finite number, got 'abc'");
  bad("normal(0,1x)", "expected a finite number, got '1x'");
  bad("normal(,1)", "mu of normal(mu,sigma): expected a finite number, got ''");
  bad("normal(0,inf)", "expected a finite number, got 'inf'");
  bad("normal(nan,1)", "expected a finite number, got 'nan'");
  bad("truncnormal(0,1,50,60)", "no probability in double precision");
  bad("lognormal(800,1)", "overflows a double");
}

// The parsed parameters against the spec's own numbers: a parser that swapped mu and sigma, or
// stored sigma^2 or log(sigma), would still give self-consistent draws, cdf() and moments.
TEST_CASE("parseDistribution: the parameters are the spec's numbers, in the spec's order") {
  using acuav::sampling::DistributionKind;
  struct Case {
    const char* spec;
    DistributionKind kind;
    std::vector<double> p;
  };
  const std::vector<Case> cases{
      {"normal(1.5,0.2)", DistributionKind::kNormal, {1.5, 0.2}},
      {"normal(-3,7)", DistributionKind::kNormal, {-3, 7}},
      {"uniform(0.9,1.1)", DistributionKind::kUniform, {0.9, 1.1}},
      {"uniform(-1e-3,2e-3)", DistributionKind::kUniform, {-1e-3, 2e-3}},
      {"lognormal(-2,0.5)", DistributionKind::kLognormal, {-2, 0.5}},
      {"truncnormal(1,0.1,1.05,1.3)", DistributionKind::kTruncNormal, {1, 0.1, 1.05, 1.3}},
  };
  for (const Case& c : cases) {
    INFO(c.spec);
    const Distribution d = parseDistribution(c.spec);
    CHECK(d.kind == c.kind);
    for (std::size_t i = 0; i < c.p.size(); ++i) CHECK(d.p[i] == c.p[i]);  // exact: decimal -> nearest double
  }
}

namespace {

// Reference CDFs written here from their textbook definitions, independent of sampling.hpp's
// cdf(): Phi(z) = erfc(-z / sqrt 2) / 2; uniform (x - a) / (b - a); lognormal Phi((ln x - mu) /
// sigma); the truncated normal (Phi(z) - Phi(alpha)) / (Phi(beta) - Phi(alpha)).
double refPhi(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }
double refNormalCdf(double x, double mu, double sigma) { return refPhi((x - mu) / sigma); }
double refUniformCdf(double x, double a, double b) { return x <= a ? 0.0 : (x >= b ? 1.0 : (x - a) / (b - a)); }
double refLognormalCdf(double x, double mu, double sigma) {
  return x <= 0 ? 0.0 : refPhi((std::log(x) - mu) / sigma);
}
double refTruncNormalCdf(double x, double mu, double sigma, double a, double b) {
  if (x <= a) return 0.0;
  if (x >= b) return 1.0;
  const double fa = refPhi((a - mu) / sigma), fb = refPhi((b - mu) / sigma);
  return (refPhi((x - mu) / sigma) - fa) / (fb - fa);
}

}  // namespace

TEST_CASE("every distribution: 20000 draws match a reference CDF written in the test (KS), with the "
          "spec's own numbers as its parameters") {
  // The reference takes the spec's numbers, not the parsed ones: a parser that swapped or
  // squared a parameter fails here even though its own cdf() agrees with its own draws.
  auto ks = [](const std::string& spec, std::uint64_t seed, auto ref) {
    INFO(spec << ", seed " << seed);
    CHECK(ksDistance(draws(parseDistribution(spec), seed), ref) < kKsCritical);
  };
  ks("normal(1.5,0.2)", 21, [](double x) { return refNormalCdf(x, 1.5, 0.2); });
  ks("normal(-3,7)", 22, [](double x) { return refNormalCdf(x, -3, 7); });
  ks("uniform(0.9,1.1)", 23, [](double x) { return refUniformCdf(x, 0.9, 1.1); });
  ks("uniform(-1e-3,2e-3)", 24, [](double x) { return refUniformCdf(x, -1e-3, 2e-3); });
  ks("lognormal(0,0.1)", 25, [](double x) { return refLognormalCdf(x, 0, 0.1); });
  ks("lognormal(-2,0.5)", 26, [](double x) { return refLognormalCdf(x, -2, 0.5); });
  ks("truncnormal(0,1,-1,2)", 27, [](double x) { return refTruncNormalCdf(x, 0, 1, -1, 2); });
  ks("truncnormal(1,0.1,1.05,1.3)", 28, [](double x) { return refTruncNormalCdf(x, 1, 0.1, 1.05, 1.3); });

  // The check has power: the same draws against a reference with sigma and mu swapped, or with
  // sigma^2 for sigma, are far outside the critical value.
  const std::vector<double> x = draws(parseDistribution("normal(1.5,0.2)"), 21);
  CHECK(ksDistance(x, [](double v) { return refNormalCdf(v, 0.2, 1.5); }) > 10 * kKsCritical);
  CHECK(ksDistance(x, [](double v) { return refNormalCdf(v, 1.5, 0.04); }) > 10 * kKsCritical);
}
