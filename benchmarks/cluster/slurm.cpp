#include "benchmarks/cluster/slurm.h"

#include <regex>
#include <sstream>

#include "cell/error.h"

namespace cb::cluster {
namespace {

bool HasSpace(const std::string& s) { return s.find_first_of(" \t\r\n") != std::string::npos; }

// "#SBATCH --key=value" lines of what every job asks.
void JobLines(std::ostringstream& s, const SlurmOptions& o, const std::string& time) {
  s << "#SBATCH --ntasks=1\n";
  s << "#SBATCH --time=" << time << "\n";
  if (!o.mem.empty()) s << "#SBATCH --mem=" << o.mem << "\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
}

std::string RunArgsText(const std::vector<std::string>& args) {
  std::string t;
  for (const auto& a : args) {
    t += ' ';
    t += ShellQuote(a);
  }
  return t;
}

bool SetsJobs(const std::vector<std::string>& args) {
  for (const auto& a : args)
    if (a == "-j" || a == "--jobs" || a.rfind("--jobs=", 0) == 0 ||
        (a.size() > 2 && a.rfind("-j", 0) == 0))
      return true;
  return false;
}

}  // namespace

bool SlurmOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  // Slurm's time formats: minutes, m:s, h:m:s, d-h, d-h:m, d-h:m:s
  static const std::regex kTime(R"(^(\d+-\d+(:\d+){0,2}|\d+(:\d+){0,2})$)");
  static const std::regex kMem(R"(^\d+[KMGT]?$)");
  static const std::regex kName(R"(^[A-Za-z0-9_.,+-]+$)");
  if (shards < 1 || shards > 100000) return fail("--shards must be in [1, 100000]");
  if (cpus < 1 || cpus > 1024) return fail("--cpus must be in [1, 1024]");
  if (!std::regex_match(time, kTime))
    return fail("--time '" + time + "': expected minutes, h:m:s or d-h:m:s (sbatch --time)");
  if (!std::regex_match(merge_time, kTime))
    return fail("--merge-time '" + merge_time + "': expected minutes, h:m:s or d-h:m:s");
  if (!mem.empty() && !std::regex_match(mem, kMem))
    return fail("--mem '" + mem + "': expected a size such as 4000 (MB) or 4G (sbatch --mem)");
  if (!partition.empty() && !std::regex_match(partition, kName))
    return fail("--partition '" + partition + "': expected a partition name (or a list)");
  if (!std::regex_match(job_name, kName))
    return fail("--job-name '" + job_name + "': letters, digits and _.,+- only");
  return true;
}

std::string ShardFolder(const SlurmStudy& s, int k) {
  return s.out + "/shards/" + std::to_string(k);
}
std::string MergedFolder(const SlurmStudy& s) { return s.out + "/run"; }
std::string ScriptFolder(const SlurmStudy& s) { return s.out + "/slurm"; }

void CheckStudy(const SlurmStudy& s) {
  std::string why;
  if (!s.options.IsValid(&why)) throw Error("slurm: " + why);
  for (const auto& [name, path] : {std::pair<std::string, std::string>{"--out", s.out},
                                   {"the working folder", s.workdir},
                                   {"the program", s.program}}) {
    if (path.empty() || path[0] != '/')
      throw Error("slurm: " + name + " '" + path + "' must be an absolute path");
    if (HasSpace(path))
      throw Error("slurm: " + name + " '" + path +
                  "' holds white space, which #SBATCH lines cannot carry");
  }
  if (s.run_args.empty()) throw Error("slurm: no suite to run");
  for (const auto& a : s.run_args) {
    for (const char* own : {"--out", "-o", "--resume", "--shard", "--list-trials"}) {
      const std::string o = own;
      if (a == o || a.rfind(o + "=", 0) == 0)
        throw Error("slurm: the run options hold '" + a +
                    "', which the job scripts set themselves (each shard's folder is "
                    "OUT/shards/K; give --out to clothbench slurm)");
    }
  }
}

std::string ShardArrayScript(const SlurmStudy& s) {
  CheckStudy(s);
  const SlurmOptions& o = s.options;
  const int n = o.shards;
  std::ostringstream t;
  t << "#!/bin/bash\n"
    << "# clothbench study on Slurm (docs/cluster.md): array task K runs shard K/" << n << " of\n"
    << "#   clothbench run" << RunArgsText(s.run_args) << "\n"
    << "# into " << s.out << "/shards/K. A folder that already holds trials.jsonl is resumed,\n"
    << "# so resubmitting a failed task runs only its missing trials:\n"
    << "#   sbatch --array=K " << ScriptFolder(s) << "/shards.sbatch\n"
    << "#SBATCH --job-name=" << o.job_name << "\n"
    << "#SBATCH --array=0-" << n - 1 << "\n"
    << "#SBATCH --cpus-per-task=" << o.cpus << "\n";
  JobLines(t, o, o.time);
  t << "#SBATCH --chdir=" << s.workdir << "\n"
    << "#SBATCH --output=" << ScriptFolder(s) << "/logs/shard-%a-%A.out\n"
    << "set -euo pipefail\n"
    << "k=\"${SLURM_ARRAY_TASK_ID:?submit this script with sbatch, as a job array}\"\n"
    << "dir=" << ShellQuote(s.out + "/shards") << "/\"$k\"\n"
    << "if [ -f \"$dir/trials.jsonl\" ]; then where=(--resume \"$dir\"); else where=(--out "
       "\"$dir\"); fi\n"
    << "exec " << ShellQuote(s.program) << " run" << RunArgsText(s.run_args);
  if (!SetsJobs(s.run_args)) t << " -j " << o.cpus;
  t << " --shard \"$k/" << n << "\" \"${where[@]}\"\n";
  return t.str();
}

std::string MergeJobScript(const SlurmStudy& s) {
  CheckStudy(s);
  const SlurmOptions& o = s.options;
  std::ostringstream t;
  t << "#!/bin/bash\n"
    << "# Merges the " << o.shards << " shards of the study into " << MergedFolder(s)
    << " (docs/cluster.md);\n"
    << "# submitted with --dependency=afterok:<array job> --kill-on-invalid-dep=yes.\n"
    << "#SBATCH --job-name=" << o.job_name << "-merge\n"
    << "#SBATCH --cpus-per-task=1\n";
  JobLines(t, o, o.merge_time);
  t << "#SBATCH --chdir=" << s.workdir << "\n"
    << "#SBATCH --output=" << ScriptFolder(s) << "/logs/merge-%j.out\n"
    << "set -euo pipefail\n"
    << "shards=()\n"
    << "for k in $(seq 0 " << o.shards - 1 << "); do shards+=(" << ShellQuote(s.out + "/shards")
    << "/\"$k\"); done\n"
    << "exec " << ShellQuote(s.program) << " merge " << ShellQuote(MergedFolder(s))
    << " \"${shards[@]}\"\n";
  return t.str();
}

std::string SubmitScript(const SlurmStudy& s) {
  CheckStudy(s);
  const std::string dir = ScriptFolder(s);
  std::ostringstream t;
  t << "#!/bin/bash\n"
    << "# Submits the study (docs/cluster.md): the " << s.options.shards
    << " shards as one job array, then the merge,\n"
    << "# which starts when every task has ended with exit code 0 and is cancelled when one has "
       "not.\n"
    << "set -euo pipefail\n"
    << "array=$(sbatch --parsable " << ShellQuote(dir + "/shards.sbatch") << ")\n"
    << "array=\"${array%%;*}\"\n"
    << "merge=$(sbatch --parsable --dependency=afterok:\"$array\" --kill-on-invalid-dep=yes "
    << ShellQuote(dir + "/merge.sbatch") << ")\n"
    << "merge=\"${merge%%;*}\"\n"
    << "echo \"array job $array (" << s.options.shards << " shards), merge job $merge\"\n";
  return t.str();
}

std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'')
      q += "'\\''";
    else
      q += c;
  }
  return q + "'";
}

std::string ParseSbatchJobId(const std::string& output) {
  static const std::regex kId(R"(^\s*(\d+)(;[^\s]*)?\s*$)");
  std::smatch m;
  // the id is the last non-empty line (sbatch may warn before it)
  std::istringstream in(output);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  if (!std::regex_match(last, m, kId))
    throw Error("sbatch --parsable printed no job id: '" + output + "'");
  return m[1].str();
}

}  // namespace cb::cluster
