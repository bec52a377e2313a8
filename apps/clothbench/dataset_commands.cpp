// clothbench dataset make: a simulated clothes dataset in the layout of the thesis's CloPeMa
// clothes dataset (thesis 5.4.1; sim/clothes_dataset.h, docs/recognition.md "Simulated dataset").

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "apps/clothbench/commands.h"
#include "cell/error.h"
#include "sim/clothes_dataset.h"

namespace cb::app {

void RegisterDatasetCommands(CLI::App& app) {
  CLI::App* group = app.add_subcommand("dataset", "simulated clothes datasets (thesis 5.4.1 layout)");
  group->require_subcommand(1);
  CLI::App* cmd = group->add_subcommand(
      "make", "crumpled and flat garments rendered to DIR/NN/clothes_N_capture_M_{rgb,depth,mask}.png");
  auto o = std::make_shared<sim::ClothesDatasetOptions>();
  auto sensor = std::make_shared<std::string>("ideal");
  auto categories = std::make_shared<std::string>();
  cmd->add_option("--out", o->out, "dataset folder")->required();
  cmd->add_option("--sensor", *sensor, "ideal (rendered depth) or xtion (Xtion noise model)")
      ->capture_default_str();
  cmd->add_option("--xtion-out", o->xtion_out,
                  "also write the same states through the Xtion model to this folder");
  cmd->add_option("--categories", *categories,
                  "comma-separated subset of tshirt,shirt,sweater,jeans,towel (default all)");
  cmd->add_option("--items", o->items, "items per category")->capture_default_str();
  cmd->add_option("--configs", o->configs, "configurations per item, the last one flat")
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed of the items and the crumples")->capture_default_str();
  cmd->add_option("--spacing", o->spacing, "cloth node spacing [m]")->capture_default_str();
  cmd->add_option("--max-drops", o->max_drops, "crumple drops per configuration: 1..N")
      ->capture_default_str();
  cmd->add_option("--camera-height", o->camera_height, "camera height over the table [m]")
      ->capture_default_str();
  cmd->callback([=] {
    if (*sensor != "ideal" && *sensor != "xtion")
      throw Error("dataset make: --sensor must be ideal or xtion, not '" + *sensor + "'");
    o->xtion = *sensor == "xtion";
    if (!categories->empty()) {
      o->categories.clear();
      std::stringstream ss(*categories);
      for (std::string c; std::getline(ss, c, ',');)
        if (!c.empty()) o->categories.push_back(c);
    }
    std::string why;
    if (!o->IsValid(&why)) throw Error("dataset make: " + why);
    const sim::ClothesDatasetStats s = sim::MakeClothesDataset(
        *o, [](int i, int n, const std::string& name, bool skipped, double sec) {
          if (skipped)
            spdlog::info("[{}/{}] {}: complete, skipped", i + 1, n, name);
          else
            spdlog::info("[{}/{}] {}: {:.2f} s", i + 1, n, name, sec);
        });
    spdlog::info("{} samples written, {} skipped; {:.2f} s per written sample", s.written,
                 s.skipped, s.written ? s.seconds_written / s.written : 0.0);
  });

  CLI::App* imp = group->add_subcommand(
      "import", "a masked-less depth map of a garment on a table into the dataset layout");
  struct ImportArgs {
    std::string depth, out;
    int category = 1, item = 1, configuration = 1;
    sim::ImportDepthOptions options;
  };
  auto ia = std::make_shared<ImportArgs>();
  imp->add_option("--depth", ia->depth, "16-bit depth PNG")->required();
  imp->add_option("--units", ia->options.units, "metres per unit of the PNG (CTU maps: 0.001)")
      ->capture_default_str();
  imp->add_option("--above", ia->options.above, "garment: this far above the table plane [m]")
      ->capture_default_str();
  imp->add_option("--out", ia->out, "dataset folder")->required();
  imp->add_option("--category", ia->category, "NN")->capture_default_str();
  imp->add_option("--item", ia->item, "N")->capture_default_str();
  imp->add_option("--configuration", ia->configuration, "M")->capture_default_str();
  imp->callback([ia] {
    const int px = sim::ImportDepthMap(ia->depth, ia->out, ia->category, ia->item,
                                       ia->configuration, ia->options);
    spdlog::info("{}: {} garment pixels written to {}", ia->depth, px, ia->out);
  });
}

}  // namespace cb::app
