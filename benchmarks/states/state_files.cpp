#include "benchmarks/states/state_files.h"

#include <filesystem>

#include "benchmarks/dual_arm/states.h"
#include "benchmarks/states/crumpled_state.h"
#include "cell/error.h"
#include "sim/crumple.h"
#include "sim/snapshot.h"

namespace cb::bench {
namespace fs = std::filesystem;

void StateFiles::Ensure(const StateRecipe& r, const std::string& file) {
  std::mutex* m;
  {
    std::lock_guard<std::mutex> lock(map_mu_);
    m = &per_file_[file];
  }
  std::lock_guard<std::mutex> lock(*m);
  if (fs::exists(file)) return;
  sim::ClothWorldOptions world;
  if (r.solver_iterations) world.solver_iterations = *r.solver_iterations;
  const sim::ClothMaterial material =
      r.material.empty() ? sim::ClothMaterial{} : sim::LoadMaterialYaml(r.material);
  const sim::Snapshot s = r.kind == StateRecipe::Kind::kTowel
                              ? MakeTowelState(material, r.seed, world)
                              : MakeCrumpledState(material, r.seed, r.drops, world);
  std::error_code ec;
  fs::create_directories(fs::path(file).parent_path(), ec);
  if (ec) throw Error(file + ": cannot create its folder: " + ec.message());
  const std::string tmp = file + ".tmp";
  sim::SaveSnapshot(tmp, s.material, s.state);
  fs::rename(tmp, file);
}

}  // namespace cb::bench
