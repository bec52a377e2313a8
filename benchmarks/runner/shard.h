#pragma once
// Shards of a trial list (docs/cluster.md): `--shard K/N` runs the K-th of N slices of a suite's
// full, ordered trial list, so that N machines (a Slurm job array) share one study. The slice is
// a pure function of the list of trial ids: the trials are ranked by a 64-bit FNV-1a hash of
// their id (ties by position), and the trial of rank r belongs to shard r mod N. Every trial
// keeps its id and seed (the suites fix both before slicing), so a trial's record does not
// depend on N or K, and shard sizes differ by at most one. Dealing out by hash rank rather than
// by position: a suite's list is a product (states x methods, items x trials) whose inner
// factor would otherwise line up with N (two methods and an even N put every trial of one
// method in the even shards), and trials of one state or one method share a cost.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace cb::bench {

/// The slice `index` of `count` (0 <= index < count); {0, 1} is the whole list.
struct Shard {
  int index = 0;
  int count = 1;

  bool IsWhole() const { return count == 1; }
  /// "K/N".
  std::string Name() const { return std::to_string(index) + "/" + std::to_string(count); }
  bool IsValid(std::string* why) const;
};

/// Parses "K/N" (whole numbers, 0 <= K < N <= 100000); throws cb::Error
/// "--shard 'TEXT': <problem>" naming what is wrong.
Shard ParseShard(const std::string& text);

/// The 64-bit FNV-1a hash of `id` (Fowler, Noll, Vo), the rank key of the slice rule.
uint64_t TrialIdHash(const std::string& id);

/// The positions (0-based, ascending: list order) of the trials of `shard` in `trial_ids`.
std::vector<size_t> ShardPositions(const std::vector<std::string>& trial_ids, const Shard& shard);

/// The ids of `trial_ids` in `shard`, in list order.
std::vector<std::string> ShardOf(const std::vector<std::string>& trial_ids, const Shard& shard);

}  // namespace cb::bench
