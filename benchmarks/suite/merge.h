#pragma once
// clothbench merge: shard folders of one study (`clothbench run SUITE --shard K/N`, written by
// RunSuite) into one run folder whose trials.jsonl holds every trial once, in the order of the
// suite's trial list, so that its records and report equal those of the run made without
// shards (docs/cluster.md). The shards must come from one build (git revision) and one run
// definition (RunJsonDefinition: options but -j, trial list, seeds, suite); every trial of the
// list must have a record, else nothing is written and the error names the missing trials.

#include <string>
#include <vector>

namespace cb::bench {

struct MergeSummary {
  int shards = 0;        ///< shard folders merged (= the shards' count)
  int trials = 0;        ///< records written
  int failed = 0;        ///< of them with status "failed" (as in a run without shards)
  int files_copied = 0;  ///< other files of the shards (strips/, pictures/, states/)
  std::vector<std::string> warnings;  ///< what the record reader said about the shards' files
};

/// Merges `shard_dirs` (any order) into `out_dir` (created): trials.jsonl, run.json (the shards'
/// run definition; `command` = `command_line`; `date` the first shard's start; `wall_time_s`
/// from the first shard's start to the last one's end; `merged` lists each shard's folder,
/// command, date, machine, wall time and counts), and every other file of the shards at the
/// same relative path. Throws cb::Error naming the file and the problem for: a folder without
/// run.json or trials.jsonl, a run.json that is no shard's, shards of different revisions,
/// suites, shard counts or run definitions, a shard given twice, a record in the wrong shard,
/// missing trials (named, per shard, with the folder to --resume), two shards' files at one
/// path with different bytes, or an `out_dir` that is a shard or holds a run that is no merge.
MergeSummary MergeShards(const std::string& out_dir, const std::vector<std::string>& shard_dirs,
                         const std::string& command_line);

}  // namespace cb::bench
