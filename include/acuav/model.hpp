/// \file model.hpp
/// \brief ModelTpl<Scalar>: the immutable parameters of the vehicle (Table 6.1 + aerodynamics)
///        and its load switches.
///
/// A model is built from a ModelParametersTpl (plain, mutable: the builder), validated when it
/// is built, and immutable after: every parameter is read through an accessor of the same name
/// (`model.m1()`), and a changed copy comes from `with()` or `ModelTpl(parameters)`, which
/// validate again and derive omega_switch again. So a model never holds an invalid parameter or a
/// stale derived value, and algorithms take it as `const&` without checking it.
/// Defaults are Table 6.1 and Eqs. (3.48), (3.53), (4.23), (4.24); see docs/model.md.
#pragma once

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "acuav/fwd.hpp"
#include "acuav/math/rotation.hpp"

namespace acuav {

/// X-macro of every parameter: X(name, default, kind). `kind` drives validation:
/// mass (> 0), inertia (> 0), length (> 0), offset (finite), nonneg (>= 0), coeff (finite),
/// speed (> 0). The names are the JSON keys of the parameter file.
#define ACUAV_MODEL_PARAMETERS(X)                                                               \
  X(m1, 0.5243, mass)          /* base platform B1 [kg], Table 6.1 */                        \
  X(m2, 0.2567, mass)          /* upper platform B2 [kg] */                                  \
  X(m3, 0.0221, mass)          /* lower propeller B3 [kg] */                                 \
  X(m4, 0.0221, mass)          /* upper propeller B4 [kg] */                                 \
  X(J11, 0.0016, inertia)      /* B1 principal inertia about u1^(1) [kg m^2] */              \
  X(J12, 0.0016, inertia)                                                                     \
  X(J13, 0.0031, inertia)                                                                     \
  X(J21, 6.1739e-4, inertia)   /* B2 about u^(2) */                                          \
  X(J22, 6.1739e-4, inertia)                                                                  \
  X(J23, 6.7377e-4, inertia)                                                                  \
  X(J31, 7.2749e-7, inertia)   /* B3 in its non-spinning frame (= F2) */                     \
  X(J32, 7.2749e-7, inertia)                                                                  \
  X(J33, 3.4093e-5, inertia)                                                                  \
  X(J41, 7.2749e-7, inertia)   /* B4 in its non-spinning frame (= F2) */                     \
  X(J42, 7.2749e-7, inertia)                                                                  \
  X(J43, 3.4093e-5, inertia)                                                                  \
  X(c1, 0.0010, offset)        /* B -> C1 along u3^(1) [m], Eq. (2.62) */                    \
  X(c2, 0.0076, offset)        /* Q -> C2 along u3^(2) [m] */                                \
  X(b0, 0.1100, length)        /* base radius [m], Eq. (3.45) */                             \
  X(l0, 0.1200, length)        /* B -> Q along u3^(1) [m], Eq. (2.61) */                     \
  X(d0, 0.0750, length)        /* upper platform radius (Stewart) [m] */                     \
  X(h0, 0.1100, length)        /* Q -> P1 along u3^(2) [m] */                                \
  X(h1, 0.1100, length)        /* P1 -> P2 along u3^(2) [m] */                               \
  X(h_hub, 0.0120, length)     /* propeller hub height [m] (geometry only) */                \
  X(r_shaft, 0.0030, length)   /* shaft radius [m] (geometry only) */                        \
  X(tp, 0.0050, length)        /* platform plate thickness [m], Eq. (3.32) */                \
  X(hf, 0.0200, length)        /* fin height [m], Eq. (3.29) */                              \
  X(lf, 0.0569, length)        /* fin length [m], Eq. (3.29) */                              \
  X(CD, 1.17, nonneg)          /* fin drag coefficient, Eq. (3.33) */                        \
  X(g, 9.81, nonneg)           /* gravity [m/s^2]; 0 allowed for conservation checks */      \
  X(pF1, 1.346e-10, coeff)     /* lift fit, Eq. (3.48) [N s] */                              \
  X(pF2, 1.027e-5, coeff)      /* lift fit, Eq. (3.48) [N s^2] */                            \
  X(pM1, 6.779e-5, coeff)      /* low-speed drag fit, Eq. (3.53) */                          \
  X(pM2, 1.44e-6, coeff)                                                                      \
  X(pM0h, 7.674, coeff)        /* high-speed drag fit, Eq. (3.53) */                         \
  X(pM1h, -0.02154, coeff)                                                                    \
  X(pM2h, 1.508e-5, coeff)                                                                    \
  X(Kd, 0.7, nonneg)           /* passive roll/pitch damping, Eq. (4.23) [N m s] */          \
  X(cDrag, 1.17, nonneg)       /* translational drag, Eq. (4.24) [kg/m] */                   \
  X(omega_switch, 0.0, speed)  /* drag-fit hand-over [rad/s]; derived unless given (below) */  \
  X(gamma, 2.0943951023931953, offset) /* Stewart leg spacing [rad], Chapter 5 */            \
  X(phi3pp, 0.0, offset)       /* Stewart platform offset phi3'' [rad], Chapter 5 */

/// Which aerodynamic loads are on (part of the model, as MuJoCo keeps mjOption in mjModel).
/// Default: all of them (the thesis model).
struct LoadOptions {
  bool lift = true;                ///< Eqs. (3.47)-(3.50)
  bool drag_moment = true;         ///< Eqs. (3.51)-(3.55)
  bool downwash = true;            ///< Eqs. (3.28)-(3.46), with erratum 3
  bool damping = true;             ///< Eq. (4.23)
  bool translational_drag = true;  ///< Eq. (4.24), reading of docs/model.md
  /// Every aerodynamic load off: only gravity and actuation remain (mechanics checks).
  static constexpr LoadOptions none() { return {false, false, false, false, false}; }
  static constexpr LoadOptions all() { return {}; }
  constexpr bool operator==(const LoadOptions& o) const {
    return lift == o.lift && drag_moment == o.drag_moment && downwash == o.downwash &&
           damping == o.damping && translational_drag == o.translational_drag;
  }
  constexpr bool operator!=(const LoadOptions& o) const { return !(*this == o); }
};

namespace detail {
struct UncheckedModel {};  ///< tag of ModelTpl's private constructor (cast() of a valid model)
}  // namespace detail

/// The parameters of a model as a plain, mutable struct: what a ModelTpl is built from
/// (`ModelTpl(parameters)`, `model.with(...)`). Field names are the JSON keys
/// (ACUAV_MODEL_PARAMETERS); defaults are Table 6.1. Nothing is checked or derived here.
template <typename S>
struct ModelParametersTpl {
#define ACUAV_DECLARE_FIELD(name, def, kind) S name = S(def);
  ACUAV_MODEL_PARAMETERS(ACUAV_DECLARE_FIELD)
#undef ACUAV_DECLARE_FIELD

  /// True when omega_switch is given explicitly (a parameter file's key, Model(omega_switch=...)
  /// in Python, setOmegaSwitch()). False: the model derives it from the drag fits
  /// (dragFitCrossing()) when it is built, and io::toJson() and Python's to_dict() leave it out,
  /// so that a model built from this one's parameters with other fits derives it again.
  bool omega_switch_given = false;

  /// The aerodynamic loads that are on.
  LoadOptions loads{};

  /// Gives omega_switch explicitly (it then no longer follows the fits).
  void setOmegaSwitch(const S& w) {
    omega_switch = w;
    omega_switch_given = true;
  }
};

/// The vehicle's parameters and load switches, validated and immutable (see the file comment).
/// Field accessors are named as the JSON keys (ACUAV_MODEL_PARAMETERS).
///
/// Thread safety: a model is a value with no mutable state; one model may be read by any number
/// of threads at once (each with its own DataTpl).
template <typename S>
class ModelTpl {
 public:
  using Parameters = ModelParametersTpl<S>;

  /// Validation options. The massless platform is an explicit opt-in for the thesis' Chapter-5
  /// assumption (m2 = 0, J2 = 0); the CLI never sets it. With it m2, J21 and J22 may be 0, and
  /// J23 = 0 only together with m2 = J21 = J22 = 0: the mass matrix needs J23 > 0 at phi2 = 0
  /// (see validate()), so that idealisation is usable only away from phi2 = 0.
  struct ValidateOptions {
    bool allow_massless_platform = false;
  };

  /// Table 6.1 with the aerodynamic fits and every load on; omega_switch is derived from the fits.
  ModelTpl() : ModelTpl(Parameters{}) {}

  /// Builds a model from its parameters: derives omega_switch unless it is given, then checks
  /// every parameter (validate()). \throws InvalidParameterError naming the key.
  explicit ModelTpl(const Parameters& p, ValidateOptions opt = {}) : p_(p), validate_options_(opt) {
    if (!p_.omega_switch_given) p_.omega_switch = dragFitCrossing();
    warnings_ = validate(opt);
  }

  /// Table 6.1 (the same as a default-constructed model), for readability at call sites.
  static ModelTpl thesis() { return ModelTpl(); }

#define ACUAV_DECLARE_ACCESSOR(name, def, kind) \
  const S& name() const { return p_.name; }
  ACUAV_MODEL_PARAMETERS(ACUAV_DECLARE_ACCESSOR)
#undef ACUAV_DECLARE_ACCESSOR

  /// True when omega_switch was given explicitly (ModelParametersTpl::omega_switch_given).
  bool omegaSwitchGiven() const { return p_.omega_switch_given; }
  /// The aerodynamic loads that are on.
  const LoadOptions& loads() const { return p_.loads; }
  /// The parameters this model was built from (omega_switch as derived): a copy to change and
  /// build a new model from.
  const Parameters& parameters() const { return p_; }
  /// The validation options this model was built with (with() builds with the same ones).
  ValidateOptions validateOptions() const { return validate_options_; }
  /// The warnings of the validation (e.g. the rotor inertia of Table 6.1 violates the triangle
  /// inequality, erratum 5).
  const std::vector<std::string>& warnings() const { return warnings_; }

  /// A changed copy: `change(parameters&)` edits a copy of the parameters, and the result is
  /// built (validated, omega_switch derived again unless given) with this model's validation
  /// options. Example: `Model heavy = model.with([](ModelParameters& p) { p.m1 = 0.6; });`
  template <typename F> ModelTpl with(F&& change) const {
    Parameters p = p_;
    change(p);
    return ModelTpl(p, validate_options_);
  }
  /// The same parameters with other load switches.
  ModelTpl withLoads(const LoadOptions& loads) const {
    return with([&](Parameters& p) { p.loads = loads; });
  }

  /// The upper root of pM2 w^2 + pM1 w = pM2h w^2 + pM1h w + pM0h (docs/model.md, "Readings of the loads"; errata 15):
  /// about 1046 rad/s for Table 6.1. Throws if the fits never cross for w > 0.
  S dragFitCrossing() const {
    using std::sqrt;
    const S a = p_.pM2h - p_.pM2, b = p_.pM1h - p_.pM1, c = p_.pM0h;
    const S disc = b * b - S(4) * a * c;
    if (!(a != S(0)) || !(disc >= S(0)))
      throw InvalidParameterError(
          "omega_switch: the low- and high-speed drag fits (pM1 pM2, pM0h pM1h pM2h) do not cross; "
          "give omega_switch explicitly");
    const S r1 = (-b + sqrt(disc)) / (S(2) * a), r2 = (-b - sqrt(disc)) / (S(2) * a);
    const S r = r1 > r2 ? r1 : r2;
    if (!(r > S(0)))
      throw InvalidParameterError("omega_switch: the drag fits cross only at w <= 0; give it explicitly");
    return r;
  }

  /// Total mass m1 + m2 + m3 + m4.
  S totalMass() const { return p_.m1 + p_.m2 + p_.m3 + p_.m4; }

  /// Principal inertia matrices, B1 in F1 and B2..B4 in F2 (erratum 4).
  Mat3<S> J1() const { return Vec3<S>(p_.J11, p_.J12, p_.J13).asDiagonal(); }
  Mat3<S> J2() const { return Vec3<S>(p_.J21, p_.J22, p_.J23).asDiagonal(); }
  Mat3<S> J3() const { return Vec3<S>(p_.J31, p_.J32, p_.J33).asDiagonal(); }
  Mat3<S> J4() const { return Vec3<S>(p_.J41, p_.J42, p_.J43).asDiagonal(); }

  /// Every parameter and load switch equal, as doubles compare (-0 == +0, NaN != NaN).
  bool operator==(const ModelTpl& o) const {
    bool same = p_.loads == o.p_.loads;
#define ACUAV_COMPARE_FIELD(name, def, kind) same = same && p_.name == o.p_.name;
    ACUAV_MODEL_PARAMETERS(ACUAV_COMPARE_FIELD)
#undef ACUAV_COMPARE_FIELD
    return same;
  }
  bool operator!=(const ModelTpl& o) const { return !(*this == o); }

  /// The same parameters in another scalar type (autodiff). Not validated again: the values are
  /// this valid model's.
  template <typename T> ModelTpl<T> cast() const {
    typename ModelTpl<T>::Parameters p;
#define ACUAV_CAST_FIELD(name, def, kind) p.name = T(p_.name);
    ACUAV_MODEL_PARAMETERS(ACUAV_CAST_FIELD)
#undef ACUAV_CAST_FIELD
    p.omega_switch_given = p_.omega_switch_given;
    p.loads = p_.loads;
    return ModelTpl<T>(p, typename ModelTpl<T>::ValidateOptions{validate_options_.allow_massless_platform},
                       warnings_, detail::UncheckedModel{});
  }

 private:
  template <typename T> friend class ModelTpl;
  ModelTpl(const Parameters& p, ValidateOptions opt, std::vector<std::string> warnings, detail::UncheckedModel)
      : p_(p), validate_options_(opt), warnings_(std::move(warnings)) {}

  /// Checks every parameter, and the derived weight (m1 + m2 + m3 + m4) g (finite); throws
  /// InvalidParameterError naming the key. Returns the warnings
  /// (e.g. the rotor inertia of Table 6.1 violates the triangle inequality, erratum 5).
  std::vector<std::string> validate(ValidateOptions opt) const {
    // The parameters by their names (the checks below read as the equations they guard).
// NOLINTNEXTLINE(bugprone-macro-parentheses): `name` is a declarator and a member name
#define ACUAV_LOCAL_FIELD(name, def, kind) [[maybe_unused]] const S& name = p_.name;
    ACUAV_MODEL_PARAMETERS(ACUAV_LOCAL_FIELD)
#undef ACUAV_LOCAL_FIELD
    std::vector<std::string> warnings;
    auto fail = [](const char* key, const std::string& expected, double got) {
      std::ostringstream os;
      os.precision(17);
      os << "parameter '" << key << "': expected " << expected << ", got " << got;
      throw InvalidParameterError(os.str());
    };
    auto check = [&](const char* key, double v, const char* kind) {
      const std::string k(kind);
      const bool platform = opt.allow_massless_platform &&
                            (std::string(key) == "m2" || std::string(key).rfind("J2", 0) == 0);
      if (!std::isfinite(v)) fail(key, "a finite number", v);
      if ((k == "mass" || k == "inertia") && platform) {
        if (v < 0) fail(key, "a non-negative value (massless platform allowed)", v);
      } else if ((k == "mass" || k == "inertia" || k == "length" || k == "speed") && !(v > 0)) {
        fail(key, k == "inertia" ? "a positive principal inertia (positive definite)" : "a positive value", v);
      } else if (k == "nonneg" && v < 0) {
        fail(key, "a non-negative value", v);
      }
    };
#define ACUAV_CHECK_FIELD(name, def, kind) check(#name, toDouble(name), #kind);
    ACUAV_MODEL_PARAMETERS(ACUAV_CHECK_FIELD)
#undef ACUAV_CHECK_FIELD
    auto axisym = [&](const char* k1, double a, const char* k2, double b) {
      if (std::abs(a - b) > 1e-12 * std::max(std::abs(a), std::abs(b)))
        throw InvalidParameterError(std::string("parameter '") + k2 +
                                    "': a rotor must be axisymmetric (" + k1 + " == " + k2 +
                                    ") to be resolved in its non-spinning frame F2");
    };
    axisym("J31", toDouble(J31), "J32", toDouble(J32));
    axisym("J41", toDouble(J41), "J42", toDouble(J42));
    auto triangle = [&](const char* body, double a, double b, double c) {
      if (a + b < c || a + c < b || b + c < a)
        warnings.push_back(std::string("inertia of ") + body +
                           " violates the triangle inequality (no physical body has it; "
                           "erratum 5): kept as given");
    };
    // The mass matrix at phi2 = 0 (hover). With B1 at rest the upper assembly turns about Q with
    // omega_{2/1} = (-sin(phi2) phi3_dot, phi2_dot, cos(phi2) phi3_dot) in F2, and the rotors spin
    // freely about u3^(2). Eliminating the spins leaves the kinetic energy
    //   I1 (sin(phi2) phi3_dot)^2 + I2 phi2_dot^2 + J23 (cos(phi2) phi3_dot)^2,
    // with I_k = J2k + J3k + J4k + m2 c2^2 + m3 h0^2 + m4 (h0 + h1)^2 > 0 (the rotors' transverse
    // inertias and masses on the shaft), so M is positive definite at phi2 = 0 if and only if
    // J23 > 0, whatever m2 (C2 lies on the shaft and does not move when B2 turns about it), and
    // J21 = J22 = 0 never make it singular. The massless platform of Section 5.1 (m2 = 0, J2 = 0)
    // is the opt-in's idealisation and is singular there by construction; a platform with mass
    // or transverse inertia but J23 = 0 is not that idealisation and is refused.
    if (opt.allow_massless_platform && toDouble(J23) == 0 &&
        !(toDouble(m2) == 0 && toDouble(J21) == 0 && toDouble(J22) == 0)) {
      std::ostringstream os;
      os.precision(17);
      os << "parameter 'J23': expected a positive axial inertia of the platform B2 unless the whole "
            "platform is massless (m2 = J21 = J22 = J23 = 0, Section 5.1), got 0 with m2 = "
         << toDouble(m2) << ", J21 = " << toDouble(J21) << ", J22 = " << toDouble(J22)
         << ": the mass matrix is singular at phi2 = 0 (B2's turn about its shaft has no inertia)";
      throw InvalidParameterError(os.str());
    }
    // Derived quantities: the weight (m1 + m2 + m3 + m4) g must be a finite double.
    if (!std::isfinite(toDouble(totalMass()) * toDouble(g))) {
      const char* mass_keys[] = {"m1", "m2", "m3", "m4"};
      const double masses[] = {toDouble(m1), toDouble(m2), toDouble(m3), toDouble(m4)};
      int big = 0;
      for (int i = 1; i < 4; ++i)
        if (masses[i] > masses[big]) big = i;
      std::ostringstream os;
      os.precision(17);
      if (toDouble(g) > masses[big])
        os << "parameter 'g': expected a gravity whose weight (m1 + m2 + m3 + m4) g is a finite "
              "number, got "
           << toDouble(g) << " (the weight overflows with a total mass of " << toDouble(totalMass())
           << " kg)";
      else
        os << "parameter '" << mass_keys[big] << "': expected a mass whose weight (m1 + m2 + m3 + m4) "
           << "g is a finite number, got " << masses[big] << " (the weight overflows with g = "
           << toDouble(g) << ")";
      throw InvalidParameterError(os.str());
    }
    triangle("B1 (J11 J12 J13)", toDouble(J11), toDouble(J12), toDouble(J13));
    if (!(opt.allow_massless_platform && toDouble(m2) == 0))
      triangle("B2 (J21 J22 J23)", toDouble(J21), toDouble(J22), toDouble(J23));
    triangle("B3 (J31 J32 J33)", toDouble(J31), toDouble(J32), toDouble(J33));
    triangle("B4 (J41 J42 J43)", toDouble(J41), toDouble(J42), toDouble(J43));
    return warnings;
  }

  template <typename T> static double toDouble(const T& v) {
    if constexpr (std::is_arithmetic_v<T>) return static_cast<double>(v);
    else return static_cast<double>(v.value());
  }

  Parameters p_;
  ValidateOptions validate_options_;
  std::vector<std::string> warnings_;
};

using ModelParameters = ModelParametersTpl<double>;

}  // namespace acuav
