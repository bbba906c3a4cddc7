/// \file sampling.hpp
/// \brief Monte-Carlo sampling for sweeps: a counter-based generator (Philox4x32-10), the
///        standard normal CDF and quantile, and the distributions of `acuav sweep --sample`
///        (normal, uniform, lognormal, truncated normal) with their spec parser.
///
/// Reproducibility: a draw is a pure function of (seed, sample index, stream), with no state
/// carried from one draw to the next. So run i of a Monte-Carlo sweep draws the same numbers
/// whichever thread, shard or machine runs it, and in whatever order (docs/cli.md, "Sampling").
/// Every draw is one uniform u in (0, 1) pushed through the distribution's inverse CDF
/// (inversion, one u per draw), never std::*_distribution (whose algorithms differ between
/// standard libraries).
///
/// Depends on the standard library only (the scenario floor of docs' architecture sketch).
#pragma once

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "acuav/errors.hpp"

namespace acuav::sampling {

// ---- the generator ---------------------------------------------------------------------------

using PhiloxCounter = std::array<std::uint32_t, 4>;
using PhiloxKey = std::array<std::uint32_t, 2>;

/// Philox4x32-10 (Salmon, Moraes, Dror, Shaw, "Parallel random numbers: as easy as 1, 2, 3",
/// SC'11): a bijection of the 128-bit counter, keyed by 64 bits; 10 rounds, the multipliers and
/// Weyl key increments of the paper (and of Random123's philox.h). Checked against Random123's
/// known-answer vectors (tests/test_sampling.cpp).
constexpr PhiloxCounter philox4x32_10(PhiloxCounter ctr, PhiloxKey key) noexcept {
  constexpr std::uint64_t kM0 = 0xD2511F53u, kM1 = 0xCD9E8D57u;
  constexpr std::uint32_t kW0 = 0x9E3779B9u, kW1 = 0xBB67AE85u;
  for (int round = 0; round < 10; ++round) {
    if (round > 0) key = {key[0] + kW0, key[1] + kW1};
    const std::uint64_t p0 = kM0 * ctr[0], p1 = kM1 * ctr[2];
    ctr = {static_cast<std::uint32_t>(p1 >> 32) ^ ctr[1] ^ key[0], static_cast<std::uint32_t>(p1),
           static_cast<std::uint32_t>(p0 >> 32) ^ ctr[3] ^ key[1], static_cast<std::uint32_t>(p0)};
  }
  return ctr;
}

/// A uniform number in the open interval (0, 1) for (seed, index, stream): Philox4x32-10 with
/// key = seed and counter = (index low, index high, stream, 0); the top 53 bits k of its first
/// two words give (k + 1/2) 2^-53, so neither 0 nor 1 ever comes out.
inline double uniform01(std::uint64_t seed, std::uint64_t index, std::uint32_t stream) noexcept {
  const PhiloxCounter c = philox4x32_10(
      {static_cast<std::uint32_t>(index), static_cast<std::uint32_t>(index >> 32), stream, 0u},
      {static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)});
  const std::uint64_t bits = (static_cast<std::uint64_t>(c[0]) << 32 | c[1]) >> 11;
  return (static_cast<double>(bits) + 0.5) * 0x1p-53;
}

// ---- the standard normal ---------------------------------------------------------------------

/// Phi(x) = erfc(-x / sqrt 2) / 2: accurate to a few ulp also deep in the lower tail.
inline double normalCdf(double x) noexcept { return 0.5 * std::erfc(-x * 0.70710678118654752440); }

/// Q(x) = 1 - Phi(x) = erfc(x / sqrt 2) / 2, accurate in the upper tail.
inline double normalSf(double x) noexcept { return 0.5 * std::erfc(x * 0.70710678118654752440); }

/// Phi^-1(p) for p in (0, 1): Wichura's algorithm AS 241 (PPND16, Applied Statistics 37 (1988)
/// 477-484), relative error about 1e-16. The coefficients are those of the paper, as printed
/// in CPython's statistics.py (which carries the paper's hash sums). NaN outside (0, 1).
inline double normalQuantile(double p) noexcept {
  // Horner's scheme from the highest coefficient down, as the paper evaluates it.
  auto poly = [](double r, const std::array<double, 8>& c) {
    double v = c[0];
    for (std::size_t k = 1; k < c.size(); ++k) v = v * r + c[k];
    return v;
  };
  if (!(p > 0.0 && p < 1.0)) return std::numeric_limits<double>::quiet_NaN();
  const double q = p - 0.5;
  if (std::abs(q) <= 0.425) {
    const double r = 0.180625 - q * q;
    return q *
           poly(r, {2.5090809287301226727e+3, 3.3430575583588128105e+4, 6.7265770927008700853e+4,
                    4.5921953931549871457e+4, 1.3731693765509461125e+4, 1.9715909503065514427e+3,
                    1.3314166789178437745e+2, 3.3871328727963666080e+0}) /
           poly(r, {5.2264952788528545610e+3, 2.8729085735721942674e+4, 3.9307895800092710610e+4,
                    2.1213794301586595867e+4, 5.3941960214247511077e+3, 6.8718700749205790830e+2,
                    4.2313330701600911252e+1, 1.0});
  }
  double r = std::sqrt(-std::log(q < 0.0 ? p : 1.0 - p));
  double x = 0;
  if (r <= 5.0) {
    r -= 1.6;
    x = poly(r, {7.74545014278341407640e-4, 2.27238449892691845833e-2, 2.41780725177450611770e-1,
                 1.27045825245236838258e+0, 3.64784832476320460504e+0, 5.76949722146069140550e+0,
                 4.63033784615654529590e+0, 1.42343711074968357734e+0}) /
        poly(r, {1.05075007164441684324e-9, 5.47593808499534494600e-4, 1.51986665636164571966e-2,
                 1.48103976427480074590e-1, 6.89767334985100004550e-1, 1.67638483018380384940e+0,
                 2.05319162663775882187e+0, 1.0});
  } else {
    r -= 5.0;
    x = poly(r, {2.01033439929228813265e-7, 2.71155556874348757815e-5, 1.24266094738807843860e-3,
                 2.65321895265761230930e-2, 2.96560571828504891230e-1, 1.78482653991729133580e+0,
                 5.46378491116411436990e+0, 6.65790464350110377720e+0}) /
        poly(r, {2.04426310338993978564e-15, 1.42151175831644588870e-7, 1.84631831751005468180e-5,
                 7.86869131145613259100e-4, 1.48753612908506148525e-2, 1.36929880922735805310e-1,
                 5.99832206555887937690e-1, 1.0});
  }
  return q < 0.0 ? -x : x;
}

/// The standard normal density phi(x).
inline double normalPdf(double x) noexcept { return 0.39894228040143267794 * std::exp(-0.5 * x * x); }

// ---- the distributions -----------------------------------------------------------------------

enum class DistributionKind { kNormal, kUniform, kLognormal, kTruncNormal };

/// One distribution of `--sample PATH=SPEC`, made by parseDistribution() (which checks the
/// parameters) and then only read.
///  - normal(mu, sigma):            mean mu, standard deviation sigma > 0;
///  - uniform(a, b):                a < b;
///  - lognormal(mu, sigma):         exp(N(mu, sigma^2)): mu and sigma > 0 of the logarithm;
///  - truncnormal(mu, sigma, a, b): N(mu, sigma^2) conditioned on [a, b], a < b.
struct Distribution {
  DistributionKind kind = DistributionKind::kNormal;
  std::array<double, 4> p{};  ///< the parameters in the order of the spec
  std::string text;           ///< the canonical spec, e.g. "uniform(0.9,1.1)" (shortest round trip)
  // Truncated normal only, fixed by parseDistribution(): the standardized bounds and the CDF
  // (or, when the interval lies above the mean, the survival function) at them.
  double alpha = 0, beta = 0, cdf_a = 0, cdf_b = 0;
  bool upper = false;  ///< the interval lies above the mean: invert Q = 1 - Phi, not Phi

  /// The inverse CDF at u in (0, 1); for the truncated normal clamped into [a, b] (rounding).
  double quantile(double u) const noexcept {
    switch (kind) {
      case DistributionKind::kNormal: return p[0] + p[1] * normalQuantile(u);
      case DistributionKind::kUniform: return p[0] + (p[1] - p[0]) * u;
      case DistributionKind::kLognormal: return std::exp(p[0] + p[1] * normalQuantile(u));
      case DistributionKind::kTruncNormal: {
        // Phi(z) = Phi(alpha) + u (Phi(beta) - Phi(alpha)); in the upper half through Q, so that
        // an interval far above the mean keeps its precision (Q(alpha) is tiny, Phi(alpha) ~ 1).
        const double z = upper ? -normalQuantile(cdf_a - u * (cdf_a - cdf_b))
                               : normalQuantile(cdf_a + u * (cdf_b - cdf_a));
        const double x = p[0] + p[1] * z;
        return x < p[2] ? p[2] : (x > p[3] ? p[3] : x);
      }
    }
    return std::numeric_limits<double>::quiet_NaN();
  }

  /// The CDF at x (the closed form the tests compare the draws against).
  double cdf(double x) const noexcept {
    switch (kind) {
      case DistributionKind::kNormal: return normalCdf((x - p[0]) / p[1]);
      case DistributionKind::kUniform: return x <= p[0] ? 0.0 : (x >= p[1] ? 1.0 : (x - p[0]) / (p[1] - p[0]));
      case DistributionKind::kLognormal: return x <= 0 ? 0.0 : normalCdf((std::log(x) - p[0]) / p[1]);
      case DistributionKind::kTruncNormal: {
        if (x <= p[2]) return 0.0;
        if (x >= p[3]) return 1.0;
        const double z = (x - p[0]) / p[1];
        return upper ? (cdf_a - normalSf(z)) / (cdf_a - cdf_b) : (normalCdf(z) - cdf_a) / (cdf_b - cdf_a);
      }
    }
    return std::numeric_limits<double>::quiet_NaN();
  }

  /// The mean, in closed form (truncated normal: mu + sigma (phi(alpha) - phi(beta)) / Z).
  double mean() const noexcept {
    switch (kind) {
      case DistributionKind::kNormal: return p[0];
      case DistributionKind::kUniform: return 0.5 * (p[0] + p[1]);
      case DistributionKind::kLognormal: return std::exp(p[0] + 0.5 * p[1] * p[1]);
      case DistributionKind::kTruncNormal: return p[0] + p[1] * (normalPdf(alpha) - normalPdf(beta)) / mass();
    }
    return std::numeric_limits<double>::quiet_NaN();
  }

  /// The variance, in closed form (truncated normal: sigma^2 [1 + (alpha phi(alpha) - beta
  /// phi(beta)) / Z - ((phi(alpha) - phi(beta)) / Z)^2]).
  double variance() const noexcept {
    switch (kind) {
      case DistributionKind::kNormal: return p[1] * p[1];
      case DistributionKind::kUniform: return (p[1] - p[0]) * (p[1] - p[0]) / 12.0;
      case DistributionKind::kLognormal: {
        const double s2 = p[1] * p[1];
        return std::expm1(s2) * std::exp(2 * p[0] + s2);
      }
      case DistributionKind::kTruncNormal: {
        const double z = mass(), d = (normalPdf(alpha) - normalPdf(beta)) / z;
        return p[1] * p[1] * (1 + (alpha * normalPdf(alpha) - beta * normalPdf(beta)) / z - d * d);
      }
    }
    return std::numeric_limits<double>::quiet_NaN();
  }

  /// Truncated normal: Z = Phi(beta) - Phi(alpha), the probability of [a, b] under N(mu, sigma^2).
  double mass() const noexcept { return upper ? cdf_a - cdf_b : cdf_b - cdf_a; }
};

namespace detail {

/// The shortest text that reads back to v (std::to_chars), with the exponent as 1e-4, 2e20.
inline std::string samplingShortest(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string t(buf, r.ptr);
  const std::size_t e = t.find('e');
  if (e != std::string::npos) {
    std::size_t d = e + 1;
    if (t[d] == '+') t.erase(d, 1);
    else if (t[d] == '-') ++d;
    while (d + 1 < t.size() && t[d] == '0') t.erase(d, 1);
  }
  return t;
}

inline std::string_view samplingTrim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace detail

/// Parses SPEC: normal(mu,sigma) | uniform(a,b) | lognormal(mu,sigma) |
/// truncnormal(mu,sigma,a,b); spaces around the numbers are allowed.
/// \throws InvalidInputError with one line that names the spec and what is wrong, e.g.
///         "distribution 'normal(1,0)': sigma must be > 0, got 0".
inline Distribution parseDistribution(std::string_view spec) {
  const std::string quoted = "distribution '" + std::string(spec) + "': ";
  auto fail = [&](const std::string& msg) { throw InvalidInputError(quoted + msg); };
  const char* const kForms =
      "expected normal(mu,sigma), uniform(a,b), lognormal(mu,sigma) or truncnormal(mu,sigma,a,b)";
  const std::string_view s = detail::samplingTrim(spec);
  const std::size_t open = s.find('(');
  if (open == std::string_view::npos || s.back() != ')') fail(kForms);
  const std::string_view name = detail::samplingTrim(s.substr(0, open));
  struct Form {
    std::string_view name;
    DistributionKind kind;
    std::array<const char*, 4> params;
    std::size_t count;
  };
  static constexpr std::array<Form, 4> kKnown{{
      {"normal", DistributionKind::kNormal, {"mu", "sigma", "", ""}, 2},
      {"uniform", DistributionKind::kUniform, {"a", "b", "", ""}, 2},
      {"lognormal", DistributionKind::kLognormal, {"mu", "sigma", "", ""}, 2},
      {"truncnormal", DistributionKind::kTruncNormal, {"mu", "sigma", "a", "b"}, 4},
  }};
  const Form* form = nullptr;
  for (const Form& f : kKnown)
    if (f.name == name) form = &f;
  if (form == nullptr) fail("unknown distribution '" + std::string(name) + "'; " + kForms);
  std::string usage = std::string(form->name) + "(";
  for (std::size_t k = 0; k < form->count; ++k) usage += std::string(k ? "," : "") + form->params[k];
  usage += ")";

  // The numbers between the parentheses.
  std::vector<std::string_view> parts;
  const std::string_view inner = s.substr(open + 1, s.size() - open - 2);
  for (std::size_t b = 0;;) {
    const std::size_t e = inner.find(',', b);
    parts.push_back(inner.substr(b, e == std::string_view::npos ? std::string_view::npos : e - b));
    if (e == std::string_view::npos) break;
    b = e + 1;
  }
  if (parts.size() != form->count)
    fail("expected " + usage + " (" + std::to_string(form->count) + " numbers), got " +
         std::to_string(parts.size()) + (parts.size() == 1 ? " number" : " numbers"));
  Distribution d;
  d.kind = form->kind;
  for (std::size_t k = 0; k < form->count; ++k) {
    std::string_view t = detail::samplingTrim(parts[k]);
    const std::string shown(t);
    if (!t.empty() && t.front() == '+') t.remove_prefix(1);
    double v = 0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size() || !std::isfinite(v)) {
      std::string msg(form->params[k]);
      msg.append(" of ").append(usage).append(": expected a finite number, got '").append(shown).append("'");
      fail(msg);
    }
    d.p[k] = v;
  }
  auto positive = [&](std::size_t k) {
    if (!(d.p[k] > 0)) fail(std::string(form->params[k]) + " must be > 0, got " + detail::samplingShortest(d.p[k]));
  };
  auto ordered = [&](std::size_t a, std::size_t b) {
    if (!(d.p[a] < d.p[b]))
      fail("expected " + std::string(form->params[a]) + " < " + form->params[b] + ", got " +
           detail::samplingShortest(d.p[a]) + " and " + detail::samplingShortest(d.p[b]));
  };
  switch (d.kind) {
    case DistributionKind::kNormal: positive(1); break;
    case DistributionKind::kUniform: ordered(0, 1); break;
    case DistributionKind::kLognormal:
      positive(1);
      if (!std::isfinite(std::exp(d.p[0] + 9 * d.p[1])))
        fail("exp(mu + 9 sigma) overflows a double; got mu = " + detail::samplingShortest(d.p[0]) +
             ", sigma = " + detail::samplingShortest(d.p[1]));
      break;
    case DistributionKind::kTruncNormal: {
      positive(1);
      ordered(2, 3);
      d.alpha = (d.p[2] - d.p[0]) / d.p[1];
      d.beta = (d.p[3] - d.p[0]) / d.p[1];
      d.upper = d.alpha > 0;
      d.cdf_a = d.upper ? normalSf(d.alpha) : normalCdf(d.alpha);
      d.cdf_b = d.upper ? normalSf(d.beta) : normalCdf(d.beta);
      // Below ~1e-300 the inversion runs out of doubles (and such a bound is a typo anyway).
      if (!(d.mass() > 1e-300))
        fail("[a, b] lies " + detail::samplingShortest(d.upper ? d.alpha : -d.beta) +
             " sigma from mu: no probability in double precision");
      break;
    }
  }
  d.text = std::string(form->name) + "(";
  for (std::size_t k = 0; k < form->count; ++k) d.text += (k ? "," : "") + detail::samplingShortest(d.p[k]);
  d.text += ")";
  return d;
}

/// The draw of `dist` for sample `index` of stream `stream` (one stream per sampled parameter)
/// under `seed`: dist.quantile(uniform01(seed, index, stream)).
inline double draw(const Distribution& dist, std::uint64_t seed, std::uint64_t index, std::uint32_t stream) noexcept {
  return dist.quantile(uniform01(seed, index, stream));
}

/// One sampled parameter of a sweep (`--sample PATH=SPEC`): where it goes and how it is drawn.
struct SampledParameter {
  std::string path;   ///< canonical scenario path, as the sweep resolves it
  Distribution dist;
};

/// A Monte-Carlo plan: `samples` draws of every parameter under one seed. Parameter k of
/// sample s is draw(params[k].dist, seed, s, k): stream k is the parameter's place in the
/// list, so a draw depends on (seed, s, k) only, and appending a parameter leaves the draws of
/// the others unchanged. The sweep combines it with a grid: run r = g * samples + s.
struct SamplePlan {
  std::vector<SampledParameter> params;
  std::uint64_t seed = 0;
  std::size_t samples = 1;

  /// The values of sample `s`, one per parameter, in the order of `params`.
  std::vector<double> point(std::size_t s) const {
    std::vector<double> v(params.size());
    for (std::size_t k = 0; k < params.size(); ++k)
      v[k] = draw(params[k].dist, seed, s, static_cast<std::uint32_t>(k));
    return v;
  }
};

}  // namespace acuav::sampling
