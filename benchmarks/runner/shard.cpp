#include "benchmarks/runner/shard.h"

#include <algorithm>
#include <cctype>
#include <numeric>

#include "cell/error.h"

namespace cb::bench {
namespace {

constexpr int kMaxShards = 100000;

// A whole number of at most 6 digits, or -1.
int ParseCount(const std::string& s) {
  if (s.empty() || s.size() > 6) return -1;
  for (char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c))) return -1;
  return std::stoi(s);
}

}  // namespace

bool Shard::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (count < 1 || count > kMaxShards)
    return fail("the number of shards must be in [1, " + std::to_string(kMaxShards) + "], got " +
                std::to_string(count));
  if (index < 0 || index >= count)
    return fail("the shard index must be in [0, " + std::to_string(count - 1) + "], got " +
                std::to_string(index));
  return true;
}

Shard ParseShard(const std::string& text) {
  const size_t slash = text.find('/');
  if (slash == std::string::npos)
    throw Error("--shard '" + text + "': expected K/N, e.g. 0/4 (the first of four shards)");
  const int k = ParseCount(text.substr(0, slash));
  const int n = ParseCount(text.substr(slash + 1));
  if (k < 0 || n < 0)
    throw Error("--shard '" + text + "': K and N must be whole numbers, e.g. 0/4");
  Shard s{k, n};
  std::string why;
  if (!s.IsValid(&why)) throw Error("--shard '" + text + "': " + why);
  return s;
}

uint64_t TrialIdHash(const std::string& id) {
  uint64_t h = 14695981039346656037ull;  // FNV-1a 64-bit offset basis
  for (unsigned char c : id) {
    h ^= c;
    h *= 1099511628211ull;  // FNV-1a 64-bit prime
  }
  return h;
}

std::vector<size_t> ShardPositions(const std::vector<std::string>& trial_ids, const Shard& shard) {
  std::string why;
  if (!shard.IsValid(&why)) throw Error("shard " + shard.Name() + ": " + why);
  if (shard.IsWhole()) {
    std::vector<size_t> all(trial_ids.size());
    std::iota(all.begin(), all.end(), size_t{0});
    return all;
  }
  std::vector<std::pair<uint64_t, size_t>> ranked(trial_ids.size());
  for (size_t i = 0; i < trial_ids.size(); ++i) ranked[i] = {TrialIdHash(trial_ids[i]), i};
  std::sort(ranked.begin(), ranked.end());
  std::vector<size_t> mine;
  for (size_t r = 0; r < ranked.size(); ++r)
    if (static_cast<int>(r % static_cast<size_t>(shard.count)) == shard.index)
      mine.push_back(ranked[r].second);
  std::sort(mine.begin(), mine.end());
  return mine;
}

std::vector<std::string> ShardOf(const std::vector<std::string>& trial_ids, const Shard& shard) {
  std::vector<std::string> out;
  for (size_t i : ShardPositions(trial_ids, shard)) out.push_back(trial_ids[i]);
  return out;
}

}  // namespace cb::bench
