#pragma once
// Cloth states made on demand as snapshot files, once per file even when several trials ask at
// the same time (e.g. both perception methods' trials of one random state). Written to a
// temporary name and renamed, so a crash never leaves a half-written state behind.

#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>

namespace cb::bench {

/// How to make a state.
struct StateRecipe {
  enum class Kind {
    kCrumpled,  ///< flat cloth, `drops` random grasp-lift-drops, more until crumpled
                ///< (benchmarks/states/crumpled_state.h MakeCrumpledState)
    kTowel,     ///< flat towel, the towel crumpling (benchmarks/dual_arm/states.h MakeTowelState)
  };
  Kind kind = Kind::kCrumpled;
  std::string material;  ///< material YAML; "" = the default material (kCrumpled only)
  std::uint64_t seed = 0;
  int drops = 0;
  std::optional<int> solver_iterations;  ///< the simulation's, as the cell that runs it
};

class StateFiles {
 public:
  /// Makes `file` from `recipe` unless it exists. Throws cb::Error naming the file on failure.
  void Ensure(const StateRecipe& recipe, const std::string& file);

 private:
  std::mutex map_mu_;
  std::map<std::string, std::mutex> per_file_;
};

}  // namespace cb::bench
