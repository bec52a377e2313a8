#pragma once
// Shards of a trial list (docs/cluster.md): `--shard K/N` runs the K-th of N slices of a suite's
// full, ordered trial list, so that N machines (a Slurm job array) share one study. The slice is
// a pure function of the trial's position in that list: trial i belongs to shard i mod N. Every
// trial keeps its id and seed (the suites fix both before slicing), so a trial's record does not
// depend on N or K, and shard sizes differ by at most one. Round robin rather than contiguous
// blocks: neighbouring trials share a cloth state or an item and so a cost, and dealing them out
// one by one spreads the expensive states over all shards.

#include <cstddef>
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
  /// Whether trial `position` (0-based in the full list) is in this shard.
  bool Holds(size_t position) const {
    return static_cast<int>(position % static_cast<size_t>(count)) == index;
  }
  bool IsValid(std::string* why) const;
};

/// Parses "K/N" (whole numbers, 0 <= K < N <= 100000); throws cb::Error
/// "--shard 'TEXT': <problem>" naming what is wrong.
Shard ParseShard(const std::string& text);

/// The items of `all` in `shard`, in their order.
template <class T>
std::vector<T> ShardOf(const std::vector<T>& all, const Shard& shard) {
  std::vector<T> out;
  for (size_t i = 0; i < all.size(); ++i)
    if (shard.Holds(i)) out.push_back(all[i]);
  return out;
}

}  // namespace cb::bench
