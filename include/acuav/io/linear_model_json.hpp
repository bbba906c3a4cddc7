/// \file linear_model_json.hpp
/// \brief The JSON text of a LinearModel (analysis/linearize.hpp): what `acuav linearize` prints
///        and `acuav.LinearModel.to_json()` returns. One object {"x": [state names], "u": [input
///        names], "A": [[...]], "B": [[...]], "modes": [{"re", "im", "wn", "zeta", "algebraic",
///        "geometric", "stability", "controllable", "uncontrollable_directions", "dominant"}],
///        "verdict": {"unstable", "marginal", "stable"}, "controllable_rank": r}, numbers with 17
///        significant digits (they read back to the same doubles). Writes no file.
#pragma once

#include <string>
#include <vector>

#include "acuav/analysis/linearize.hpp"
#include "acuav/analysis/modal.hpp"
#include "acuav/io/number_format.hpp"

namespace acuav::io {

/// "unstable", "marginal" or "stable".
inline const char* stabilityName(Stability s) {
  return s == Stability::unstable ? "unstable" : s == Stability::marginal ? "marginal" : "stable";
}

/// The JSON object of `m` (see the file comment), with a final '\n': one mode per distinct
/// eigenvalue, the rows of A and B one per line. A and B must be finite (linearize() throws
/// otherwise).
inline std::string linearModelJson(const LinearModel& m) {
  auto names = [](const std::vector<std::string>& v) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) {
      s += i ? ", \"" : "\"";
      s += v[i];
      s += '"';
    }
    return s + "]";
  };
  auto matrix = [](const Eigen::MatrixXd& M) {
    std::string s = "[";
    for (Eigen::Index i = 0; i < M.rows(); ++i) {
      s += i ? ",\n    " : "\n    ";
      s += jsonArray(M.row(i));
    }
    return s + "]";
  };
  std::string s = "{\"x\": " + names(m.x_names) + ",\n \"u\": " + names(m.u_names) + ",\n \"A\": " +
                  matrix(m.A) + ",\n \"B\": " + matrix(m.B) + ",\n \"modes\": [";
  for (std::size_t k = 0; k < m.modal.modes.size(); ++k) {
    const Mode& md = m.modal.modes[k];
    s += k ? ",\n   " : "\n   ";
    s += "{\"re\": " + formatNumber(md.re) + ", \"im\": " + formatNumber(md.im) + ", \"wn\": " + formatNumber(md.wn) +
         ", \"zeta\": " + formatNumber(md.zeta) + ", \"algebraic\": " + std::to_string(md.algebraic) +
         ", \"geometric\": " + std::to_string(md.geometric) + ", \"stability\": \"" + stabilityName(md.stability) +
         "\", \"controllable\": " + (md.controllable ? "true" : "false") +
         ", \"uncontrollable_directions\": " + std::to_string(md.uncontrollable_directions) +
         ", \"dominant\": " + names(md.dominant) + "}";
  }
  const ModalAnalysis& ma = m.modal;
  return s + "],\n \"verdict\": {\"unstable\": " + std::to_string(ma.unstable) +
         ", \"marginal\": " + std::to_string(ma.marginal) + ", \"stable\": " + std::to_string(ma.stable) +
         "},\n \"controllable_rank\": " + std::to_string(ma.controllable_rank) + "}\n";
}

}  // namespace acuav::io
