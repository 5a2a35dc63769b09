// `semanticmesh merge`: the shards of a district run (`run --shard K/N`) as one run folder,
// byte for byte what a one-process run writes.

#include <iostream>

#include "commands.hpp"
#include "job_printer.hpp"
#include "semanticmesh/app/cli.hpp"
#include "semanticmesh/pipeline/district_job.hpp"

namespace semanticmesh::app {

void add_merge_command(CLI::App& app, int& exit_code) {
  struct MergeArgs {
    std::vector<std::string> shards;
    std::string out;
    bool quiet = false;
  };
  auto a = std::make_shared<MergeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "merge",
      "Combine the output folders of `run --shard K/N` (every K of one N, each once) into one "
      "run folder: buildings/, remainder/, textures/, journal.jsonl, report.json, "
      "components.csv, metadata.xml and tileset.json as a one-process run writes them. Files "
      "are hard-linked where possible (else copied); the shard folders stay as they are. "
      "Exit 2 when a shard is missing, given twice, unfinished or of another run.");
  cmd->add_option("shards", a->shards, "the shards' output folders, in any order")->required();
  cmd->add_option("--out", a->out, "the merged run folder (new, or an earlier merge's)")
      ->required();
  cmd->add_flag("--quiet", a->quiet, "no summary line on stdout");
  cmd->callback([a, &exit_code] {
    JobPrinter printer;
    const pipeline::JobSummary s =
        pipeline::merge_shards(a->shards, a->out, printer.events(/*quiet=*/a->quiet));
    if (!a->quiet && !s.what.empty()) print_summary(s);
    exit_code = exit_status(s);
  });
}

}  // namespace semanticmesh::app
