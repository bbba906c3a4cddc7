// `acuav sweep-merge`: joins the outputs of `acuav sweep --shard K/N` (all N) into the file the
// unsharded sweep writes (io/sweep_csv.hpp checks and sorts them; docs/cli.md, "acuav sweep").
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "acuav/io/sweep_csv.hpp"
#include "common.hpp"

namespace acuav::cli {
namespace {

struct MergeArgs {
  std::string out;
  std::vector<std::string> inputs;
};

int runMerge(const MergeArgs& a) {
  CommandFiles files;  // --out may not be one of the shards
  for (const std::string& name : a.inputs) files.input("shard", name);
  files.output("--out", a.out);
  files.check();
  const io::SweepMerge merged = io::mergeSweepShards(a.inputs);
  const std::unique_ptr<io::AtomicFile> out = openOutput("--out", a.out);
  merged.write(out->stream());
  out->commit();
  std::cerr << "acuav sweep-merge: " << a.inputs.size() << " files, " << merged.runs << " runs -> " << a.out << "\n";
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
