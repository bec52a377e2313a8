// clothbench recognition features: the L-S-T-B clothing-recognition features (thesis 5.3.3-5.3.4,
// docs/recognition.md "Features") of a clothes dataset or of one depth map, written as a feature
// file (CSV or NPY).
//
//   clothbench recognition features --dataset DIR --train-codebook CB.txt --out F.csv
//   clothbench recognition features --dataset DIR --codebook CB.txt --out F.npy
//   clothbench recognition features --depth D.png --mask M.png --codebook CB.txt --out F.csv
//   clothbench recognition features --dataset DIR --features finddd --train-codebook CB.txt ...

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "apps/clothbench/commands.h"
#include "cell/error.h"
#include "perception/recognition/features/extract.h"

namespace cb::app {
namespace {

struct FeatureArgs {
  std::string dataset, depth, mask, codebook, train_codebook, out, features = "lstb";
  int finddd_region = 43, finddd_stride = 0;
  int item = 0, category = 0, configuration = 0;
  int codebook_samples = 100000;
  std::uint64_t seed = 1;
  bool kinect = false;
};

void RunFeatures(const FeatureArgs& a) {
  namespace rc = cb::perception::recognition;
  if (a.dataset.empty() == a.depth.empty())
    throw Error("recognition features: give exactly one of --dataset DIR or --depth PNG");
  if (!a.depth.empty() && a.mask.empty())
    throw Error("recognition features: --depth needs --mask PNG (the garment's mask)");
  if (a.codebook.empty() == a.train_codebook.empty())
    throw Error("recognition features: give exactly one of --codebook FILE or --train-codebook FILE");
  const auto ends = [&](const char* e) {
    return a.out.size() >= 4 && a.out.compare(a.out.size() - 4, 4, e) == 0;
  };
  if (!ends(".csv") && !ends(".npy"))
    throw Error("recognition features: --out " + a.out + ": use a .csv or .npy file");
  if (a.features != "lstb" && a.features != "finddd")
    throw Error("recognition features: --features must be lstb or finddd, not '" + a.features + "'");
  const rc::FeatureSet set = a.features == "lstb" ? rc::FeatureSet::kLstb : rc::FeatureSet::kFinddd;
  rc::FindddOptions finddd;
  finddd.region = a.finddd_region;
  finddd.stride = a.finddd_stride;
  rc::FeatureOptions options;
  if (a.kinect) options.surface = perception::SurfaceOptions::KinectVga();
  rc::Codebook codebook;
  if (!a.codebook.empty()) codebook = rc::Codebook::Load(a.codebook);  // fail early
  std::vector<rc::FeatureInput> inputs;
  if (!a.dataset.empty()) {
    inputs = rc::LoadDatasetInputs(a.dataset);
  } else {
    rc::FeatureInput in;
    const std::string depth = a.depth, mask = a.mask;
    in.load = [depth, mask] { return rc::LoadDatasetFrame(depth, mask); };
    in.name = a.depth;
    in.item = a.item;
    in.category = a.category;
    in.configuration = a.configuration;
    inputs.push_back(in);
  }
  if (a.codebook.empty()) {
    const Eigen::MatrixXf d =
        rc::CollectDescriptors(inputs, options, a.codebook_samples, a.seed, set, finddd);
    spdlog::info("codebook: k-means on {} {} descriptors of {} depth maps", d.rows(),
                 set == rc::FeatureSet::kLstb ? "BSP" : "FINDDD", inputs.size());
    rc::KMeansOptions ko;
    ko.K = set == rc::FeatureSet::kLstb ? 256 : 512;  // thesis 5.4.2
    ko.seed = a.seed;
    ko.max_train = std::max<int>(ko.K, a.codebook_samples);
    codebook = rc::TrainCodebook(d, ko);
    codebook.kind = set == rc::FeatureSet::kLstb ? "bsp" : "finddd";
    codebook.Save(a.train_codebook);
    spdlog::info("codebook written to {}", a.train_codebook);
  }
  const rc::FeatureTable table = rc::ExtractFeatureTable(
      inputs, codebook, options,
      [](int i, int n, const rc::FeatureInput& in, const rc::FeatureVector& v) {
        spdlog::info("[{}/{}] {}: {} ridge px, {} BSP descriptors, {}", i + 1, n, in.name,
                     v.ridge_points, v.bsp_descriptors, v.timings.Summary());
      },
      set, finddd);
  rc::WriteFeatureTable(a.out, table);
  spdlog::info("{} rows of {} features ({}) written to {}", table.Rows(),
               table.layout.Dimension(), table.layout.ToString(), a.out);
}

}  // namespace

void RegisterRecognitionCommands(CLI::App& app) {
  CLI::App* rec = app.add_subcommand("recognition", "clothing recognition (thesis ch. 5)");
  rec->require_subcommand(1);
  auto args = std::make_shared<FeatureArgs>();
  CLI::App* f = rec->add_subcommand(
      "features", "L-S-T-B features (LBP 174, SI 9, TSD 100, BSP/LLC 256) to a CSV or NPY file");
  f->add_option("--dataset", args->dataset, "clothes dataset: DIR/NN/clothes_N_capture_M_{depth,mask}.png");
  f->add_option("--depth", args->depth, "one depth map (16-bit PNG, 0.1 mm units)");
  f->add_option("--mask", args->mask, "its garment mask (8-bit PNG)");
  f->add_option("--item", args->item, "item id written for --depth");
  f->add_option("--category", args->category, "category written for --depth");
  f->add_option("--configuration", args->configuration, "configuration written for --depth");
  f->add_option("--codebook", args->codebook, "BSP codebook file to use");
  f->add_option("--train-codebook", args->train_codebook,
                "train the BSP codebook (K = 256) on the inputs and write it here");
  f->add_option("--codebook-samples", args->codebook_samples,
                "descriptors for k-means (thesis 5.4.2: 100000)");
  f->add_option("--seed", args->seed, "seed of the descriptor sampling and k-means");
  f->add_option("--features", args->features,
                "lstb (LBP+SI+TSD+BSP/LLC, 539) or finddd (FINDDD + BoF baseline, 512)");
  f->add_option("--finddd-region", args->finddd_region,
                "FINDDD region side [px] (thesis 5.4.2: 43 at VGA, 85 at 16 MP)");
  f->add_option("--finddd-stride", args->finddd_stride,
                "FINDDD grid step [px] (0 = region / 2)");
  f->add_flag("--kinect", args->kinect, "surface options for Kinect-like VGA depth (46 px patches)");
  f->add_option("--out", args->out, "feature file (.csv or .npy)")->required();
  f->callback([args] { RunFeatures(*args); });
}

}  // namespace cb::app
