#include "benchmarks/runner/shard.h"

#include <cctype>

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

}  // namespace cb::bench
