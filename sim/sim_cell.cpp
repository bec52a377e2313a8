#include "sim/sim_cell.h"

#include "cell/error.h"

namespace cb::sim {

bool SimCellOptions::IsValid(std::string* why) const {
  return world.IsValid(why) && action.IsValid(why) && camera.IsValid(why) && render.IsValid(why);
}

// Renders the world's cloth and table; the renderer (OSMesa context) is created lazily.
class SimCell::Sensor_ : public DepthSensor {
 public:
  Sensor_(const ClothWorld* world, const SimCellOptions* options)
      : world_(world), options_(options) {}
  CameraModel Camera() const override { return options_->camera; }

 protected:
  Frame DoCapture() override {
    if (!renderer_) renderer_ = std::make_unique<DepthRenderer>(options_->camera, options_->render);
    const TriangleMesh cloth = world_->ClothMesh();
    const TriangleMesh table = world_->TableMesh();
    return renderer_->Render({&table, &cloth}, world_->Time());
  }

 private:
  const ClothWorld* world_;
  const SimCellOptions* options_;
  std::unique_ptr<DepthRenderer> renderer_;
};

namespace {
SimCellOptions Checked(const SimCellOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw Error("sim cell: " + why);
  return o;
}
}  // namespace

SimCell::SimCell(const ClothMaterial& material, const SimCellOptions& options)
    : options_(Checked(options)),
      world_(std::make_unique<ClothWorld>(material, options_.world, 0.0)),
      sensor_(std::make_unique<Sensor_>(world_.get(), &options_)) {}

SimCell::SimCell(const Snapshot& snapshot, const SimCellOptions& options)
    : options_(Checked(options)),
      world_(WorldFromSnapshot(snapshot, options_.world)),
      sensor_(std::make_unique<Sensor_>(world_.get(), &options_)) {}

SimCell::~SimCell() = default;

DepthSensor& SimCell::Sensor() { return *sensor_; }

void SimCell::SaveSnapshot(const std::string& path) const { sim::SaveSnapshot(path, *world_); }

Outcome SimCell::DoExecute(const Action& action) {
  return ExecuteAction(world_.get(), action, options_.action);
}

}  // namespace cb::sim
