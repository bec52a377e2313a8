#pragma once
// MakeCell: a Cell from a CellSpec. It sits above the backends: the only place
// that names one, so suites, policies and apps stay backend-free.

#include <memory>
#include <nlohmann/json.hpp>

#include "cell/cell.h"
#include "cell/cell_spec.h"

namespace cb {

/// A cell ready for an episode, and what its backend did to prepare the initial state.
struct MadeCell {
  std::unique_ptr<Cell> cell;
  /// E.g. the random drops of SimStateSpec::drops ({"drops": [...], "sim_time_s"}), the
  /// perturbation drawn; an empty object when nothing was done. Wall times under "timings".
  nlohmann::json preparation = nlohmann::json::object();
};

/// Builds the cell. Throws cb::Error naming the spec's field or file for anything unusable
/// (invalid spec, missing snapshot or URDF, a backend this build does not have, a simulation
/// that fails while preparing the state).
MadeCell MakeCell(const CellSpec& spec);

}  // namespace cb
