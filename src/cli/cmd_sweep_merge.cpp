// `acuav sweep-merge`: joins the outputs of `acuav sweep --shard K/N` (all N) into the file the
// unsharded sweep writes (sweep_output.hpp; docs/cli.md, "acuav sweep").
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "common.hpp"
#include "sweep_output.hpp"
#include "sweep_plan.hpp"

namespace acuav::cli {
namespace {

struct MergeArgs {
  std::string out;
  std::vector<std::string> inputs;
};

/// The comma-separated fields of a line (no quoting: sweep outputs have none).
std::vector<std::string_view> splitFields(std::string_view line) {
  std::vector<std::string_view> f;
  for (std::size_t p = 0;;) {
    const std::size_t c = line.find(',', p);
    f.push_back(line.substr(p, c == std::string_view::npos ? std::string_view::npos : c - p));
    if (c == std::string_view::npos) return f;
    p = c + 1;
  }
}

int runMerge(const MergeArgs& a) {
  CommandFiles files;  // --out may not be one of the shards
  for (const std::string& name : a.inputs) files.input("shard", name);
  files.output("--out", a.out);
  files.check();
  struct Line {
    std::size_t index;
    std::size_t file, line;
    std::string_view text;  ///< the whole line with its '\n', into texts[file]
  };
  std::vector<std::string> texts(a.inputs.size());
  std::vector<Line> rows;
  std::string first, header;
  std::vector<std::string_view> columns;  ///< the header's names, into `header`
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
    if (t.compare(0, std::strlen(kSweepMagic), kSweepMagic) != 0 || l2 == std::string::npos)
      throw UsageError(tag + ": not an acuav sweep output (expected the first line '" + kSweepMagic + "...' and a header)");
    const std::string f1 = t.substr(0, l1), f2 = t.substr(l1 + 1, l2 - l1 - 1);
    if (f == 0) {
      first = f1, header = f2;
      const std::size_t p = std::strlen(kSweepMagic), sp = first.find(' ', p);
      runs = parseCount(tag + ": runs= of the first line", first.substr(p, sp == std::string::npos ? sp : sp - p), 0, kSweepMaxRuns);
    } else if (f1 != first) {
      throw UsageError(tag + ": another sweep than '" + a.inputs[0] +
                       "' (the first lines, with the grid, scenario and t_end, differ)");
    } else if (f2 != header) {
      throw UsageError(tag + ": the column header differs from that of '" + a.inputs[0] + "'");
    }
    if (f == 0) columns = splitFields(header);
    std::size_t line = 3;
    for (std::size_t p = l2 + 1; p < t.size(); ++line) {
      const std::size_t e = t.find('\n', p);
      const std::string_view text(t.data() + p, e + 1 - p);
      const std::string where = tag + " line " + std::to_string(line);
      const std::vector<std::string_view> fields = splitFields(text.substr(0, text.size() - 1));
      if (fields.size() != columns.size())
        throw UsageError(where + ": " + std::to_string(fields.size()) + " fields, the header has " +
                         std::to_string(columns.size()));
      for (std::size_t c = 0; c < fields.size(); ++c) {
        const std::string name(columns[c]);
        const std::string err = sweepFieldError(name, fields[c], runs);
        if (!err.empty())
          // NOLINTNEXTLINE(performance-inefficient-string-concatenation): error path
          throw UsageError(where + ", column '" + name + "' (" + std::to_string(c + 1) + "): " + err + ", got '" +
                           csvSafe(std::string(fields[c].substr(0, 40))) + "'");
      }
      const std::size_t index = std::stoull(std::string(fields[0]));
      rows.push_back({index, f, line, text});
      if (rows.size() > kSweepMaxRowsInMemory) throw UsageError("sweep-merge: more than 1e7 rows");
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
  const std::unique_ptr<io::AtomicFile> out = openOutput("--out", a.out);
  std::ostream& os = out->stream();
  os << first << '\n' << header << '\n';
  for (const Line& r : rows) os << r.text;
  out->commit();
  std::cerr << "acuav sweep-merge: " << a.inputs.size() << " files, " << runs << " runs -> " << a.out << "\n";
  return 0;
}


const CommandRegistrar kSweepMerge{Command{
    "sweep-merge",
    "Merge the outputs of `acuav sweep --shard K/N` (all N) into the output of the unsharded sweep",
    [](CLI::App& sub) -> std::function<int()> {
      auto a = std::make_shared<MergeArgs>();
      sub.add_option("--out", a->out, "merged CSV (written to a temporary file, renamed on success; missing folders are created); not one of the shards")
          ->required()
          ->type_name("sweep.csv");
      sub.add_option("shards", a->inputs, "the outputs of the shards, in any order")->required()->type_name("SHARD.csv");
      sub.footer(
          "Checks that every file comes from the same sweep (identical first line and header),\n"
          "that every field holds what its column does (a number, ok/event/failed, 0/1, ...; it\n"
          "names the file, line and column), that no run appears twice and none is missing (it\n"
          "names them), sorts the rows by run index and writes them: the same bytes as the\n"
          "unsharded `acuav sweep`.\n"
          "Example: acuav sweep-merge --out sweep.csv shard_1.csv shard_2.csv shard_3.csv\n"
          "Exit status: 0 success; 2 bad input (one line on stderr; --out stays as it was).");
      return [a]() { return runMerge(*a); };
    }}};

}  // namespace
}  // namespace acuav::cli
