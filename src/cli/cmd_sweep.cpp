// `acuav sweep`: run a scenario over a parameter grid (every point a full integration, as
// `acuav simulate` does it) and write one summary row per run; `--jobs N` runs them on N
// threads, `--shard K/N` runs only every N-th of them, and `acuav sweep-merge` joins the shard
// outputs into the file the unsharded sweep writes (docs/cli.md, "acuav sweep").
//
// Determinism: a run depends only on its grid point. Every thread owns its integrator (CVODE:
// its own SUNContext), the base scenario JSON is only read, and the rows are stored by run
// index and written in that order at the end, so the file is byte-identical for every --jobs.

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "acuav/io/atomic_file.hpp"
#include "acuav/io/scenario_json.hpp"
#include "common.hpp"
#include "scenario_integrator.hpp"  // the integrators (CVODE with ACUAV_HAVE_CVODE, RK4)
#include "scenario_lookup.hpp"

namespace acuav::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// First line of every sweep output (and of every shard): the format, the number of runs of the
/// whole grid, and what defines the sweep. sweep-merge requires it to be identical in all shards.
constexpr const char* kMagic = "# acuav-sweep/1 runs=";
constexpr std::size_t kMaxRuns = 1'000'000'000;   ///< grid points in all
constexpr std::size_t kMaxRowsInMemory = 10'000'000;  ///< rows one process holds (a shard, a merge)
constexpr unsigned kMaxJobs = 1024;

// ---- the output file -------------------------------------------------------------------------

/// --out through io::AtomicFile (a temporary file, renamed by commit()), opened before any work;
/// a path that cannot be written is bad input (exit 2).
std::unique_ptr<io::AtomicFile> openOut(const std::string& path) {
  try {
    return std::make_unique<io::AtomicFile>(path);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--out: ") + e.what());
  }
}

// ---- the grid --------------------------------------------------------------------------------

/// One --vary PATH=SPEC: where in the scenario JSON, and the values it takes.
struct Axis {
  std::string path;            ///< canonical: keys joined by '.', array indices as [i]
  json::json_pointer pointer;  ///< the same place as a JSON pointer
  bool integer_target = false; ///< the scenario holds an integer there (e.g. integrator.max_steps)
  std::vector<double> values;
  std::string spec;            ///< canonical SPEC (17 significant digits) for the first line
};

/// "a.b[1][0]" or "a.b.1.0" -> the keys and indices, checked against `base` as it goes.
/// \throws UsageError naming the flag and the first step that does not exist or is no number.
void resolvePath(const std::string& flag, const std::string& text, const json& base, Axis& axis) {
  if (text.empty()) throw UsageError(flag + ": expected PATH=SPEC with a dotted PATH, got an empty PATH");
  const json* node = &base;
  std::string canonical;
  std::size_t i = 0;
  auto fail = [&](const std::string& msg) { throw UsageError(flag + ": path '" + text + "': " + msg); };
  auto where = [&] { return canonical.empty() ? std::string("the top level") : "'" + canonical + "'"; };
  auto isDigits = [](const std::string& s) {
    return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  auto stepIndex = [&](const std::string& digits) {
    if (!isDigits(digits) || digits.size() > 9) fail("expected an array index [0, 1, ...], got '" + digits + "'");
    const std::size_t k = std::stoul(digits);
    if (!node->is_array())
      fail(where() + " is " + io::detail::scenarioDescribe(*node) + ", not an array; no index " + digits);
    if (k >= node->size())
      fail(where() + " has " + std::to_string(node->size()) + " elements; no index " + digits);
    node = &(*node)[k];
    axis.pointer /= k;
    canonical += "[" + digits + "]";
  };
  while (i <= text.size()) {
    // One segment: a key (or an index, on an array), then any number of [i].
    const std::size_t end = text.find_first_of(".[", i);
    const std::string key = text.substr(i, end == std::string::npos ? std::string::npos : end - i);
    if (key.empty()) fail("empty key at character " + std::to_string(i + 1) + "; expected keys separated by '.'");
    if (key.find_first_of("], \t\"#=") != std::string::npos) fail("unexpected character in the key '" + key + "'");
    if (node->is_array() && isDigits(key)) {
      stepIndex(key);
    } else {
      if (!node->is_object())
        fail(where() + " is " + io::detail::scenarioDescribe(*node) + ", not an object; no key '" + key + "'");
      const auto it = node->find(key);
      if (it == node->end()) {
        std::string keys;
        for (auto k = node->begin(); k != node->end(); ++k) keys += (keys.empty() ? "" : ", ") + k.key();
        fail("no key '" + key + "' in " + where() + (keys.empty() ? "" : " (it has: " + keys + ")"));
      }
      node = &*it;
      axis.pointer /= key;
      canonical += (canonical.empty() ? "" : ".") + key;
    }
    i = end == std::string::npos ? text.size() : end;
    while (i < text.size() && text[i] == '[') {
      const std::size_t close = text.find(']', i);
      if (close == std::string::npos) fail("unclosed '[' at character " + std::to_string(i + 1));
      stepIndex(text.substr(i + 1, close - i - 1));
      i = close + 1;
    }
    if (i >= text.size()) break;
    if (text[i] != '.') fail("expected '.' or '[' at character " + std::to_string(i + 1) + ", got '" + text[i] + "'");
    ++i;
    if (i == text.size()) fail("ends in '.'; expected a key after it");
  }
  if (!node->is_number())
    fail("'" + canonical + "' is " + io::detail::scenarioDescribe(*node) + "; expected a number there");
  axis.path = canonical;
  axis.integer_target = node->is_number_integer();
}

/// A whole number in [lo, hi]; `what` names it in the message.
std::size_t parseCount(const std::string& what, const std::string& text, std::size_t lo, std::size_t hi) {
  const bool digits = !text.empty() && text.size() <= 10 &&
                      std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
  const unsigned long long v = digits ? std::stoull(text) : 0;
  if (!digits || v < lo || v > hi)
    throw UsageError(what + ": expected a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) +
                     ", got '" + text + "'");
  return static_cast<std::size_t>(v);
}

/// SPEC: "a:b:n" (n values from a to b, both ends included) or "v1,v2,...".
void parseSpec(const std::string& flag, const std::string& spec, Axis& axis) {
  std::vector<std::string> parts;
  const bool range = spec.find(':') != std::string::npos;
  std::stringstream ss(spec);
  for (std::string p; std::getline(ss, p, range ? ':' : ',');) parts.push_back(p);
  if (spec.empty() || spec.back() == (range ? ':' : ',')) parts.emplace_back();
  if (range) {
    if (parts.size() != 3)
      throw UsageError(flag + ": expected SPEC a:b:n (n values from a to b) or v1,v2,..., got '" + spec + "'");
    const double a = parseFiniteNumber(flag + ": a of a:b:n", parts[0]);
    const double b = parseFiniteNumber(flag + ": b of a:b:n", parts[1]);
    const std::size_t n = parseCount(flag + ": n of a:b:n", parts[2], 1, kMaxRowsInMemory);
    if (n == 1 && a != b) throw UsageError(flag + ": a:b:1 gives one value, so a and b must be equal; got '" + spec + "'");
    for (std::size_t k = 0; k < n; ++k)
      axis.values.push_back(k + 1 == n ? b : a + (b - a) * static_cast<double>(k) / static_cast<double>(n - 1));
    axis.spec = formatNumber(a) + ":" + formatNumber(b) + ":" + std::to_string(n);
  } else {
    if (parts.size() > kMaxRowsInMemory) throw UsageError(flag + ": more than 1e7 values");
    for (std::size_t k = 0; k < parts.size(); ++k) {
      axis.values.push_back(parseFiniteNumber(flag + ": value " + std::to_string(k + 1), parts[k]));
      axis.spec += (k ? "," : "") + formatNumber(axis.values.back());
    }
  }
}

Axis parseVary(const std::string& arg, const json& base) {
  const std::string flag = "--vary '" + arg + "'";
  const std::size_t eq = arg.find('=');
  if (eq == std::string::npos)
    throw UsageError(flag + ": expected PATH=SPEC, e.g. torques.T1c3.points[1][1]=0:1e-4:200");
  Axis axis;
  resolvePath(flag, arg.substr(0, eq), base, axis);
  parseSpec(flag, arg.substr(eq + 1), axis);
  return axis;
}

/// 64-bit FNV-1a, to tell the scenario files of two shards apart.
std::string digest(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// ---- one run ---------------------------------------------------------------------------------

/// What a run reports. A failed run keeps the last output time it reached.
struct Summary {
  std::string status = "ok";  ///< ok | event | failed
  std::string reason;         ///< the event, or what failed
  double t = 0;               ///< the last output time
  VecX x = VecX::Zero();      ///< the state there
  double max_roll = 0, max_pitch = 0, max_phi2 = 0;  ///< max |phi1p|, |phi2p|, |phi2| over the outputs
  long steps = 0, rhs = 0;
};

/// Observer: the last output and the maxima of the tilts.
struct SummaryObserver {
  Summary& s;
  bool any = false;
  void operator()(double t, const VecX& x) {
    any = true;
    s.t = t;
    s.x = x;
    s.max_roll = std::max(s.max_roll, std::abs(x[kRoll]));
    s.max_pitch = std::max(s.max_pitch, std::abs(x[kPitch]));
    s.max_phi2 = std::max(s.max_phi2, std::abs(x[kPhi2]));
  }
};

/// A CSV-safe reason: no commas, quotes or line breaks; at most 160 characters.
std::string csvSafe(std::string text) {
  for (char& c : text) {
    if (c == ',') c = ';';
    else if (c == '"') c = '\'';
    else if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  }
  if (text.size() > 160) text.replace(157, std::string::npos, "...");
  return text;
}

std::string shortTime(double t) {
  std::ostringstream os;
  os.precision(6);
  os << t;
  return os.str();
}

/// A short reason for a failed run, from the exception and the time the integrator reached.
std::string failureReason(const std::exception& e, double t_reached) {
  const std::string at = " at t = " + shortTime(t_reached) + " s";
#if defined(ACUAV_HAVE_CVODE)
  if (const auto* c = dynamic_cast<const CvodeError*>(&e)) return "CVODE " + c->flagName() + at;
#endif
  if (const auto* n = dynamic_cast<const NonFiniteStateError*>(&e))
    return "non-finite " + stateNames()[static_cast<std::size_t>(n->component())] + " at t = " + shortTime(n->time()) + " s";
  if (dynamic_cast<const SingularConfigurationError*>(&e))
    return std::string(std::strstr(e.what(), "gimbal lock") ? "gimbal lock" : "singular configuration") + at;
  return csvSafe(e.what());
}

/// Integrates with `sim`; a failure of the run becomes status "failed", not an exception.
template <typename Integrator>
Summary integrateSummary(Integrator& sim, const io::Scenario& s, const std::vector<double>& times) {
  Summary out;
  SummaryObserver obs{out};
  sim.setEvents(s.events.build());
  sim.setBreakpoints(s.torques.breakpoints());
  IntegratorStats stats;
  try {
    const IntegrationResult r = sim.integrate(s.t0, s.x0(), times, obs);
    stats = r.stats;
    if (r.event) out.status = "event", out.reason = csvSafe(r.event->name);
  } catch (const std::exception& e) {
    stats = sim.stats();
    out.status = "failed";
    out.reason = failureReason(e, stats.t_reached);
  }
  if (!obs.any) obs(s.t0, s.x0());
  out.steps = stats.steps;
  out.rhs = stats.totalRhsEvals();
  return out;
}

/// The scenario's integrator (as in `acuav simulate`), with no trajectory output.
Summary integrateScenario(const io::Scenario& s, const std::vector<double>& times) {
  try {
    return withScenarioIntegrator(s, [&](auto& sim) { return integrateSummary(sim, s, times); });
  } catch (const UsageError&) {
    throw;
  } catch (const std::exception& e) {  // the integrator's set-up
    Summary out;
    out.status = "failed";
    out.reason = csvSafe(e.what());
    out.t = s.t0;
    out.x = s.x0();
    return out;
  }
}

// ---- the sweep -------------------------------------------------------------------------------

struct SweepArgs {
  std::string scenario, out, t_end, jobs = "1", shard;
  std::vector<std::string> vary;
  bool quiet = false;
};

/// Everything a run needs; shared read-only by the threads.
struct Plan {
  json base;
  std::string source, base_dir;
  std::optional<double> t_end;
  std::vector<Axis> axes;
  std::size_t runs = 1;
};

/// A grid point that makes a bad scenario: bad input of the whole sweep (exit 2).
struct BadRun : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// One row of the output, and its status for the report.
struct Row {
  std::string text;  ///< with its '\n'
  char status = 0;   ///< 'o' ok, 'e' event, 'f' failed
};

/// Run `index` of the grid: its values, its scenario, its integration, its CSV row.
Row runOne(const Plan& plan, std::size_t index) {
  std::vector<double> point(plan.axes.size());
  for (std::size_t a = plan.axes.size(), r = index; a-- > 0;) {
    point[a] = plan.axes[a].values[r % plan.axes[a].values.size()];
    r /= plan.axes[a].values.size();
  }
  io::Scenario s;
  std::vector<double> times;
  try {
    json j = plan.base;
    for (std::size_t a = 0; a < point.size(); ++a) {
      const double v = point[a];
      if (plan.axes[a].integer_target && v == std::floor(v) && std::abs(v) < 9e15)
        j[plan.axes[a].pointer] = static_cast<std::int64_t>(v);
      else
        j[plan.axes[a].pointer] = v;
    }
    s = io::scenarioFromJson(j, plan.source, plan.base_dir);
    if (plan.t_end) {
      if (*plan.t_end < s.t0)
        throw UsageError("--t-end: expected a time >= t0 = " + formatNumber(s.t0) + " s, got " + formatNumber(*plan.t_end));
      s.t_end = *plan.t_end;
    }
    times = outputTimes(s.t0, s.t_end, s.dt_out);
  } catch (const std::exception& e) {
    std::string values;
    for (std::size_t a = 0; a < point.size(); ++a)
      values += (a ? ", " : "") + plan.axes[a].path + " = " + formatNumber(point[a]);
    throw BadRun("sweep run " + std::to_string(index) + (values.empty() ? "" : " (" + values + ")") + ": " + e.what());
  }
  const Summary r = integrateScenario(s, times);
  std::string row = std::to_string(index);
  auto add = [&row](const std::string& field) { row += ',' + field; };
  for (double v : point) add(formatNumber(v));
  add(r.status);
  add(r.reason);
  add(formatNumber(r.t));
  for (int c : {kX, kY, kZ, kRoll, kPitch, kYaw}) add(formatNumber(r.x[c]));
  add(formatNumber(r.max_roll));
  add(formatNumber(r.max_pitch));
  add(formatNumber(r.max_phi2));
  add(std::to_string(r.steps));
  add(std::to_string(r.rhs));
  return {row + '\n', r.status[0]};
}

std::string csvHeader(const Plan& plan) {
  std::string h = "run";
  for (const Axis& a : plan.axes) h += "," + a.path;
  return h + ",status,reason,t_final,x,y,z,phi1p,phi2p,phi3p,max_abs_phi1p,max_abs_phi2p,max_abs_phi2,steps,rhs_evals\n";
}

/// Runs body(k) for k = 0 .. count-1 on `jobs` threads (the calling thread is one of them),
/// each k exactly once, handed out in increasing order. When body throws, no further k is
/// handed out; the exception of the smallest k that threw is rethrown (every smaller k was
/// handed out before it, so this is the same k for every number of threads). `tick` runs on
/// the calling thread between its items.
template <typename Body, typename Tick>
void parallelFor(std::size_t count, unsigned jobs, Body&& body, Tick&& tick) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;
  std::size_t failed_k = std::numeric_limits<std::size_t>::max();
  std::exception_ptr failure;
  auto work = [&](bool main_thread) {
    for (;;) {
      const std::size_t k = next.fetch_add(1);
      if (k >= count || stop.load()) return;
      try {
        body(k);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (k < failed_k) failed_k = k, failure = std::current_exception();
        stop = true;
      }
      if (main_thread) tick();
    }
  };
  std::vector<std::thread> threads;
  for (unsigned t = 1; t < jobs; ++t) threads.emplace_back(work, false);
  work(true);
  for (auto& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
}

unsigned parseJobs(const std::string& text) {
  const std::size_t j = parseCount("--jobs", text, 0, kMaxJobs);
  if (j > 0) return static_cast<unsigned>(j);
  return std::max(1u, std::thread::hardware_concurrency());
}

/// "K/N" with 1 <= K <= N.
std::pair<std::size_t, std::size_t> parseShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  const std::string msg = "--shard: expected K/N with 1 <= K <= N (run the K-th of N slices), got '" + text + "'";
  if (slash == std::string::npos) throw UsageError(msg);
  const std::size_t k = parseCount("--shard: K of K/N", text.substr(0, slash), 1, kMaxRuns);
  const std::size_t n = parseCount("--shard: N of K/N", text.substr(slash + 1), 1, kMaxRuns);
  if (k > n) throw UsageError(msg);
  return {k, n};
}

int runSweep(const SweepArgs& a) {
  // 1. The scenario, read once; the base must itself be a valid scenario.
  const std::string path = resolveScenario(a.scenario);
  Plan plan;
  {
    const io::Scenario s = io::loadScenario(path);  // every check of the file, with its message
    for (const auto& w : s.warnings) std::cerr << "acuav: warning: " << path << ": " << w << "\n";
#if !defined(ACUAV_HAVE_CVODE)
    if (s.integrator.kind != io::IntegratorKind::kRk4)
      throw UsageError(std::string("scenario integrator ") + io::integratorName(s.integrator.kind) +
                       ": this acuav was built without SUNDIALS (CVODE)");
#endif
    std::ifstream in(path, std::ios::binary);
    plan.base = json::parse(in, nullptr, /*allow_exceptions=*/true, /*ignore_comments=*/true);
    plan.source = path;
    const std::string dir = fs::path(path).parent_path().string();
    plan.base_dir = dir.empty() ? "." : dir;
    if (!a.t_end.empty()) {
      plan.t_end = parseFiniteNumber("--t-end", a.t_end);
      if (*plan.t_end < s.t0)
        throw UsageError("--t-end: expected a time >= t0 = " + formatNumber(s.t0) + " s, got " + a.t_end);
    }
  }

  // 2. The grid, its slice and the threads.
  for (const std::string& v : a.vary) {
    plan.axes.push_back(parseVary(v, plan.base));
    for (std::size_t i = 0; i + 1 < plan.axes.size(); ++i)
      if (plan.axes[i].path == plan.axes.back().path)
        throw UsageError("--vary '" + v + "': the path '" + plan.axes.back().path + "' is varied twice");
    const std::size_t n = plan.axes.back().values.size();
    if (plan.runs > kMaxRuns / n) throw UsageError("--vary: the grid has more than 1e9 points");
    plan.runs *= n;
  }
  const std::pair<std::size_t, std::size_t> shard =
      a.shard.empty() ? std::pair<std::size_t, std::size_t>{1, 1} : parseShard(a.shard);
  const std::size_t shard_k = shard.first, shard_n = shard.second;  // plain variables: lambdas capture them (C++17)
  const unsigned jobs_wanted = parseJobs(a.jobs);
  const std::size_t count = shard_k - 1 < plan.runs ? (plan.runs - shard_k) / shard_n + 1 : 0;
  if (count > kMaxRowsInMemory)
    throw UsageError("--shard: " + std::to_string(count) + " runs in one process; at most 1e7: use more shards");
  const unsigned jobs = static_cast<unsigned>(std::max<std::size_t>(1, std::min<std::size_t>(jobs_wanted, count)));

  // 3. The output: fails now if it cannot be written.
  const std::unique_ptr<io::AtomicFile> out = openOut(a.out);

  // 4. The runs: this shard's are indices shard_k - 1, shard_k - 1 + shard_n, ...
  const auto start = std::chrono::steady_clock::now();
  auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  std::vector<Row> rows(count);
  std::atomic<std::size_t> done{0};
  double next_report = 1.0;
  auto tick = [&] {
    if (a.quiet || wall() < next_report) return;
    next_report = wall() + 1.0;
    std::cerr << "acuav sweep: " << done.load() << " of " << count << " runs done, " << shortTime(wall()) << " s wall\n";
  };
  try {
    parallelFor(count, jobs, [&](std::size_t k) {
      rows[k] = runOne(plan, shard_k - 1 + k * shard_n);
      ++done;
    }, tick);
  } catch (const BadRun& e) {
    throw UsageError(e.what());
  }

  // 5. Write, rename, report.
  std::string first = kMagic + std::to_string(plan.runs) + " scenario=" + fs::path(path).stem().string() +
                      " digest=fnv1a64:" + digest(plan.base.dump()) + " t_end=" +
                      (plan.t_end ? formatNumber(*plan.t_end) : std::string("scenario"));
  for (const Axis& ax : plan.axes) first += " vary=" + ax.path + "=" + ax.spec;
  std::ostream& os = out->stream();
  os << first << '\n' << csvHeader(plan);
  std::size_t ok = 0, event = 0;
  for (const Row& r : rows) {
    os << r.text;
    ok += r.status == 'o';
    event += r.status == 'e';
  }
  out->commit();
  std::cerr << "acuav sweep: " << count << " of " << plan.runs << " runs";
  if (shard_n > 1) std::cerr << " (shard " << shard_k << "/" << shard_n << ")";
  std::cerr << " in " << shortTime(wall()) << " s wall on " << jobs << (jobs == 1 ? " thread" : " threads") << ": "
            << ok << " ok, " << event << " stopped by an event, " << count - ok - event << " failed -> " << a.out << "\n";
  return 0;
}

// ---- sweep-merge -----------------------------------------------------------------------------

struct MergeArgs {
  std::string out;
  std::vector<std::string> inputs;
};

int runMerge(const MergeArgs& a) {
  struct Line {
    std::size_t index;
    std::size_t file, line;
    std::string_view text;  ///< the whole line with its '\n', into texts[file]
  };
  std::vector<std::string> texts(a.inputs.size());
  std::vector<Line> rows;
  std::string first, header;
  std::size_t runs = 0;
  for (std::size_t f = 0; f < a.inputs.size(); ++f) {
    const std::string& name = a.inputs[f];
    const std::string tag = "sweep-merge: '" + name + "'";
    if (std::find(a.inputs.begin(), a.inputs.begin() + static_cast<std::ptrdiff_t>(f), name) !=
        a.inputs.begin() + static_cast<std::ptrdiff_t>(f))
      throw UsageError(tag + " is given twice");
    std::ifstream in(name, std::ios::binary);
    if (!in) throw UsageError("sweep-merge: cannot open '" + name + "': " + std::strerror(errno));
    texts[f].assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    const std::string& t = texts[f];
    if (t.empty() || t.back() != '\n') throw UsageError(tag + ": empty or truncated (no newline at the end)");
    const std::size_t l1 = t.find('\n'), l2 = t.find('\n', l1 + 1);
    if (t.compare(0, std::strlen(kMagic), kMagic) != 0 || l2 == std::string::npos)
      throw UsageError(tag + ": not an acuav sweep output (expected the first line '" + kMagic + "...' and a header)");
    const std::string f1 = t.substr(0, l1), f2 = t.substr(l1 + 1, l2 - l1 - 1);
    if (f == 0) {
      first = f1, header = f2;
      const std::size_t p = std::strlen(kMagic), sp = first.find(' ', p);
      runs = parseCount(tag + ": runs= of the first line", first.substr(p, sp == std::string::npos ? sp : sp - p), 0, kMaxRuns);
    } else if (f1 != first) {
      throw UsageError(tag + ": another sweep than '" + a.inputs[0] +
                       "' (the first lines, with the grid, scenario and t_end, differ)");
    } else if (f2 != header) {
      throw UsageError(tag + ": the column header differs from that of '" + a.inputs[0] + "'");
    }
    std::size_t line = 3;
    for (std::size_t p = l2 + 1; p < t.size(); ++line) {
      const std::size_t e = t.find('\n', p);
      const std::string_view text(t.data() + p, e + 1 - p);
      const std::size_t comma = text.find(',');
      const std::string idx(text.substr(0, comma == std::string_view::npos ? 0 : comma));
      const std::size_t index =
          parseCount(tag + " line " + std::to_string(line) + ": run index", idx, 0, runs == 0 ? 0 : runs - 1);
      rows.push_back({index, f, line, text});
      if (rows.size() > kMaxRowsInMemory) throw UsageError("sweep-merge: more than 1e7 rows");
      p = e + 1;
    }
  }
  std::stable_sort(rows.begin(), rows.end(), [](const Line& x, const Line& y) { return x.index < y.index; });
  for (std::size_t i = 1; i < rows.size(); ++i)
    if (rows[i].index == rows[i - 1].index)
      throw UsageError("sweep-merge: run " + std::to_string(rows[i].index) + " appears twice: '" +
                       a.inputs[rows[i - 1].file] + "' line " + std::to_string(rows[i - 1].line) + " and '" +
                       a.inputs[rows[i].file] + "' line " + std::to_string(rows[i].line));
  if (rows.size() != runs) {
    std::string missing;
    std::size_t shown = 0, r = 0;
    for (std::size_t i = 0; i < runs && shown < 5; ++i) {
      if (r < rows.size() && rows[r].index == i) { ++r; continue; }
      missing += (shown++ ? ", " : "") + std::to_string(i);
    }
    throw UsageError("sweep-merge: " + std::to_string(runs - rows.size()) + " of " + std::to_string(runs) +
                     " runs missing (runs " + missing + (runs - rows.size() > shown ? ", ..." : "") +
                     "); give the outputs of every shard 1/N ... N/N");
  }
  const std::unique_ptr<io::AtomicFile> out = openOut(a.out);
  std::ostream& os = out->stream();
  os << first << '\n' << header << '\n';
  for (const Line& r : rows) os << r.text;
  out->commit();
  std::cerr << "acuav sweep-merge: " << a.inputs.size() << " files, " << runs << " runs -> " << a.out << "\n";
  return 0;
}

// ---- registration ----------------------------------------------------------------------------

const char* const kSweepFooter =
    "Grid: each --vary PATH=SPEC is one axis; several make the Cartesian product, the first\n"
    "  --vary varying slowest (run = i1 n2 n3 ... + i2 n3 ... + ... , 0-based).\n"
    "  PATH: keys of the scenario JSON joined by '.', array elements as [i] (or .i); it must\n"
    "        exist and hold a number (e.g. torques.T1c3.points[1][1], time.t_end,\n"
    "        integrator.rtol, params.m1 when params is an object).\n"
    "  SPEC: a:b:n  n evenly spaced values a + (b - a) k / (n - 1), both ends included;\n"
    "        v1,v2,...  the values listed.\n"
    "  Every point is checked like a scenario file; a bad point (e.g. t_end < t0) stops the\n"
    "  sweep with exit 2 and names the run.\n"
    "Output: a first line '# acuav-sweep/1 runs=N ...' (the grid, scenario digest, t_end), then\n"
    "  CSV: run, one column per PATH, status (ok | event | failed), reason, t_final,\n"
    "  x y z phi1p phi2p phi3p at t_final, max_abs_phi1p max_abs_phi2p max_abs_phi2 (over the\n"
    "  output times), steps, rhs_evals. One row per run, by run index, 17 significant digits;\n"
    "  the same bytes for every --jobs. A failed run (CVODE error, gimbal lock, divergence) is\n"
    "  a row with its last output time, not an abort. Written to a temporary, then renamed.\n"
    "Sharding: --shard K/N runs the runs i with i % N = K - 1 (round robin); the rows keep\n"
    "  their global index. Merge the N outputs with\n"
    "    acuav sweep-merge --out sweep.csv shard_*.csv\n"
    "  which gives the same bytes as the unsharded sweep.\n"
    "Example: 200 amplitudes of the T1c3 ramp of the open-loop scenario on 2 threads:\n"
    "  acuav sweep --scenario open-loop --vary 'torques.T1c3.points[1][1]=0:1e-4:200' \\\n"
    "              --jobs 2 --out sweep.csv\n"
    "Exit status: 0 success (also with failed runs); 2 bad input (scenario, --vary, --shard,\n"
    "  --jobs, --t-end, unwritable --out), one line on stderr; the previous --out stays intact.";

const CommandRegistrar kSweep{Command{
    "sweep",
    "Run a scenario over a parameter grid (--vary), on --jobs threads or as --shard K/N, one summary row per run",
    [](CLI::App& sub) -> std::function<int()> {
      auto a = std::make_shared<SweepArgs>();
      sub.add_option("--scenario", a->scenario, "scenario NAME (hover, open-loop, free, ...) or a FILE.json")
          ->required()
          ->type_name("NAME|FILE");
      sub.add_option("--vary", a->vary, "one grid axis: PATH=a:b:n or PATH=v1,v2,... (repeatable; see below)")
          ->type_name("PATH=SPEC")
          ->expected(1)
          ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
      sub.add_option("--t-end", a->t_end, "end time of every run [s] (default: the scenario's time.t_end)")->type_name("T");
      sub.add_option("--jobs", a->jobs, "threads (default 1; 0 = one per core)")->type_name("N");
      sub.add_option("--shard", a->shard, "run only the K-th of N round-robin slices of the grid (1-based)")
          ->type_name("K/N");
      sub.add_flag("--quiet", a->quiet, "no progress lines");
      sub.add_option("--out", a->out, "summary CSV (written to a temporary file, renamed on success)")
          ->required()
          ->type_name("sweep.csv");
      sub.footer(kSweepFooter);
      return [a]() { return runSweep(*a); };
    }}};

const CommandRegistrar kSweepMerge{Command{
    "sweep-merge",
    "Merge the outputs of `acuav sweep --shard K/N` (all N) into the output of the unsharded sweep",
    [](CLI::App& sub) -> std::function<int()> {
      auto a = std::make_shared<MergeArgs>();
      sub.add_option("--out", a->out, "merged CSV (written to a temporary file, renamed on success)")
          ->required()
          ->type_name("sweep.csv");
      sub.add_option("shards", a->inputs, "the outputs of the shards, in any order")->required()->type_name("SHARD.csv");
      sub.footer(
          "Checks that every file comes from the same sweep (identical first line and header),\n"
          "that no run appears twice and none is missing (it names them), sorts the rows by run\n"
          "index and writes them: the same bytes as the unsharded `acuav sweep`.\n"
          "Example: acuav sweep-merge --out sweep.csv shard_1.csv shard_2.csv shard_3.csv\n"
          "Exit status: 0 success; 2 bad input (one line on stderr; --out stays as it was).");
      return [a]() { return runMerge(*a); };
    }}};

}  // namespace
}  // namespace acuav::cli
