// `acuav dynamics`: direct dynamics, Eq. (3.86), for one state or a batch of states on stdin.
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "acuav/dynamics/direct_dynamics.hpp"
#include "common.hpp"

namespace acuav::cli {
namespace {

constexpr int kBatchInputs = 2 * kNq + kNQ;   // q, qd, torques: 24
constexpr int kBatchOutputs = kNq + kNR;      // qdd, R: 30

/// What element `i` of a batch line is, for messages: "q[4] (phi2p)".
std::string batchFieldName(int i) {
  std::ostringstream os;
  if (i < kNq) os << "q[" << i << "] (" << kCoordNames[i] << ")";
  else if (i < 2 * kNq) os << "qd[" << i - kNq << "] (" << kCoordNames[i - kNq] << "_dot)";
  else os << "torques[" << i - 2 * kNq << "] (" << kTorqueNames[i - 2 * kNq] << ")";
  return os.str();
}

struct DynamicsArgs {
  std::string q, qd, torques;
  bool batch = false;
  ModelOption model;
  LoadFlags loads;
};

int runSingle(const DynamicsArgs& a, CLI::App& sub) {
  for (const char* flag : {"--q", "--qd", "--torques"})
    if (sub.count(flag) == 0)
      throw UsageError(std::string("dynamics: ") + flag +
                       " is required (give --q, --qd and --torques, or use --batch)");
  const VecQ<double> q = parseVector<kNq>("--q", a.q, kCoordNames.data());
  const VecQ<double> qd = parseVector<kNq>("--qd", a.qd, kCoordNames.data());
  const VecTau<double> Q = parseVector<kNQ>("--torques", a.torques, kTorqueNames.data());
  const Model model = a.model.load().withLoads(a.loads.options());
  Data data;
  const DynamicsResult res = forwardDynamics(model, data, q, qd, Q);
  requireFiniteOutput(res.qdd, "qdd");
  requireFiniteOutput(res.R, "R");
  const std::string out = "{\"qdd\": " + jsonArray(res.qdd) + ", \"R\": " + jsonArray(res.R) + "}\n";
  std::fputs(out.c_str(), stdout);
  return std::fflush(stdout) == 0 ? 0 : 1;
}

int runBatch(const DynamicsArgs& a) {
  const Model model = a.model.load().withLoads(a.loads.options());
  Data data;
  VecQ<double> q, qd;
  VecTau<double> Q;
  Eigen::Matrix<double, kBatchOutputs, 1> row;
  std::string line, token, out;
  long line_no = 0;
  while (std::getline(std::cin, line)) {
    ++line_no;
    const std::string where = "stdin line " + std::to_string(line_no);
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;  // blank or comment
    std::istringstream in(line);
    double v[kBatchInputs];
    int n = 0;
    while (in >> token) {
      if (n < kBatchInputs) v[n] = parseFiniteNumber(where + ": " + batchFieldName(n), token);
      ++n;
    }
    if (n != kBatchInputs)
      throw UsageError(where + ": expected " + std::to_string(kBatchInputs) +
                       " whitespace-separated numbers (q[10], qd[10], torques[4]), got " +
                       std::to_string(n));
    for (int i = 0; i < kNq; ++i) q[i] = v[i], qd[i] = v[kNq + i];
    for (int i = 0; i < kNQ; ++i) Q[i] = v[2 * kNq + i];
    DynamicsResult res;
    try {
      res = forwardDynamics(model, data, q, qd, Q);
      row << res.qdd, res.R;
      requireFiniteOutput(row, "output");
    } catch (SingularConfigurationError& e) {
      e.setMessage(where + ": " + e.what());
      throw;
    } catch (const InvalidInputError& e) {
      throw UsageError(where + ": " + e.what());
    }
    out.clear();
    for (int i = 0; i < kBatchOutputs; ++i) {
      if (i) out += ' ';
      out += formatNumber(row[i]);
    }
    out += '\n';
    std::fwrite(out.data(), 1, out.size(), stdout);
  }
  if (std::cin.bad()) throw UsageError("dynamics --batch: error reading stdin");
  return std::fflush(stdout) == 0 ? 0 : 1;
}

const CommandRegistrar kDynamicsRegistrar{Command{
    "dynamics",
    "Direct dynamics, Eq. (3.86): generalized accelerations qdd (10) and reactions R (20) for "
    "a state (q, qd) and torques",
    [](CLI::App& sub) -> std::function<int()> {
      auto a = std::make_shared<DynamicsArgs>();
      auto* q = sub.add_option("--q", a->q, "generalized coordinates: 10 comma-separated numbers")
                    ->type_name("v0,...,v9");
      auto* qd = sub.add_option("--qd", a->qd, "generalized velocities: 10 comma-separated numbers")
                     ->type_name("v0,...,v9");
      auto* tq = sub.add_option("--torques", a->torques,
                                "actuation T1c3,Tc22,T233,T243 [N m]: 4 comma-separated numbers")
                     ->type_name("T1c3,Tc22,T233,T243");
      auto* batch = sub.add_flag(
          "--batch", a->batch,
          "read lines of 24 whitespace-separated numbers (q, qd, torques) from stdin and write one "
          "line of 30 numbers (qdd, then R) per input line; blank lines and lines starting with "
          "'#' are skipped");
      batch->excludes(q)->excludes(qd)->excludes(tq);
      a->model.add(sub);
      a->loads.add(sub);
      sub.footer(std::string(
                     "Output (single state): one JSON object {\"qdd\": [10 numbers], \"R\": [20 "
                     "numbers]} with 17 significant digits.\n"
                     "Output (--batch): per input line, 30 numbers with 17 significant digits; a "
                     "bad line stops with exit 2 naming the line (earlier lines are already "
                     "written).\n") +
                 kStateHelp);
      CLI::App* app = &sub;
      return [a, app]() { return a->batch ? runBatch(*a) : runSingle(*a, *app); };
    }}};

}  // namespace
}  // namespace acuav::cli
