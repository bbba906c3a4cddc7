// acuav::compiled (see dynamics_double.cpp): linearize() and makeLinearModel(), the modal
// analysis (modalAnalysis(), controllableRank()), out of line (ACUAV_COMPILED_SOURCE, fwd.hpp),
// and the linearizer's 14-direction AutoDiff solves (ACUAV_LINEARIZE_INSTANTIATIONS).
// ACUAV_COMPILED makes the double dynamics, compiled in dynamics_double.cpp, `extern` here.
#define ACUAV_COMPILED_SOURCE
#define ACUAV_COMPILED
#include "acuav/analysis/linearize.hpp"

namespace acuav {
ACUAV_LINEARIZE_INSTANTIATIONS()
}  // namespace acuav
