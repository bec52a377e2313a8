#pragma once
// SimCell: the simulated manipulation cell (cb::Cell over a ClothWorld and a virtual depth
// camera). No Bullet or OSMesa type appears here: the world and the renderer are pimpls.

#include <memory>
#include <string>

#include "cell/cell.h"
#include "sim/actions.h"
#include "sim/cloth_world.h"
#include "sim/render/depth_renderer.h"
#include "sim/snapshot.h"

namespace cb::sim {

/// Options of the simulated cell.
struct SimCellOptions {
  ClothWorldOptions world;
  ActionOptions action;
  CameraModel camera = CameraModel::DefaultOverhead();  ///< thesis 3.3: perpendicular to table
  DepthRendererOptions render;
  bool IsValid(std::string* why) const;
};

/// The simulated cell. Its sensor renders the cloth and table through `options.camera`; the
/// OSMesa context is made on the first capture (so a cell that only simulates costs none).
/// One cell per trial and thread; cells share nothing.
class SimCell : public Cell {
 public:
  /// A flat cloth resting on the table centre. Throws cb::Error for invalid inputs.
  explicit SimCell(const ClothMaterial& material, const SimCellOptions& options = {});
  /// Continues a snapshot's state bit for bit.
  explicit SimCell(const Snapshot& snapshot, const SimCellOptions& options = {});
  ~SimCell() override;

  DepthSensor& Sensor() override;
  std::string Name() const override { return "sim"; }

  ClothWorld& world() { return *world_; }
  const ClothWorld& world() const { return *world_; }
  /// Writes the current cloth state (see SaveSnapshot in sim/snapshot.h).
  void SaveSnapshot(const std::string& path) const;

 protected:
  Outcome DoExecute(const Action& action) override;

 private:
  class Sensor_;
  SimCellOptions options_;
  std::unique_ptr<ClothWorld> world_;
  std::unique_ptr<Sensor_> sensor_;
};

}  // namespace cb::sim
