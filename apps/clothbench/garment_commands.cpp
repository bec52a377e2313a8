// clothbench garment commands: garments make (the flat patterns of scenes/garments/).

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "apps/clothbench/commands.h"
#include "cell/error.h"
#include "sim/garment_pattern.h"

namespace cb::app {

void RegisterGarmentCommands(CLI::App& app) {
  auto* group = app.add_subcommand("garments", "Garment flat patterns (scenes/garments/)");
  group->require_subcommand(1);
  auto* cmd = group->add_subcommand(
      "make", "Triangulate the towel, t-shirt and shorts outlines and write NAME.obj");
  auto out = std::make_shared<std::string>();
  auto spacing = std::make_shared<double>(sim::MeshOutlineOptions{}.spacing);
  cmd->add_option("--out", *out, "folder to write the OBJ files to")->required();
  cmd->add_option("--spacing", *spacing, "node spacing [m]")->capture_default_str();
  cmd->callback([=] {
    std::error_code ec;
    std::filesystem::create_directories(*out, ec);
    if (ec) throw Error("garments make: cannot create folder " + *out + ": " + ec.message());
    sim::MeshOutlineOptions o;
    o.spacing = *spacing;
    for (const sim::GarmentOutline& g : sim::GarmentOutlines()) {
      const sim::GarmentPattern p = sim::MeshOutline(g.polygon, o);
      const std::string path = (std::filesystem::path(*out) / (g.name + ".obj")).string();
      char spec[64];
      std::snprintf(spec, sizeof(spec), "%.4g", o.spacing);
      sim::WritePatternObj(path, p, g.description + "; clothbench garments make --spacing " + spec);
      spdlog::info("wrote {}: {} nodes, {} triangles, {:.4f} m^2 (outline {:.4f} m^2)", path,
                   p.vertices.size(), p.triangles.size(), p.Area(), sim::PolygonArea(g.polygon));
    }
  });
}

}  // namespace cb::app
