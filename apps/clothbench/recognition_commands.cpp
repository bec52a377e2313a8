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
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "apps/clothbench/commands.h"
#include "cell/error.h"
#include "perception/recognition/features/extract.h"
#include "perception/recognition/experiment/group_cv.h"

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


struct CvArgs {
  std::string features, classifier = "svm-rbf", out, blocks, class_names, predict;
  int folds = 5, repeats = 10;
  std::uint64_t seed = 1;
  bool no_block_study = false;
};

std::vector<std::string> SplitCommas(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream ss(s);
  for (std::string w; std::getline(ss, w, ',');)
    if (!w.empty()) v.push_back(w);
  return v;
}

std::string Pct(double v) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.1f", 100 * v);
  return b;
}

void RunCv(const CvArgs& a) {
  namespace rc = cb::perception::recognition;
  namespace fs = std::filesystem;
  rc::MakeExperimentClassifier(a.classifier);  // a bad name fails first
  if (a.folds < 2) throw Error("recognition cv: --folds must be >= 2");
  if (a.repeats < 1) throw Error("recognition cv: --repeats must be >= 1");
  const rc::FeatureTable table = rc::ReadFeatureTable(a.features);
  if (table.Rows() == 0) throw Error("recognition cv: " + a.features + " has no rows");
  std::vector<int> cats;
  const Eigen::VectorXi y = rc::CategoryLabels(table, &cats);
  if (cats.size() < 2)
    throw Error("recognition cv: " + a.features + " has only one category; need two or more");
  std::vector<std::string> names = SplitCommas(a.class_names);
  if (names.empty()) {
    // The thesis dataset's folder order 01..05 (thesis 5.4.1, sim/clothes_dataset.h).
    static const char* k[] = {"t-shirt", "shirt", "sweater", "jeans", "towel"};
    for (int c : cats) names.push_back(c >= 1 && c <= 5 ? k[c - 1] : "category " + std::to_string(c));
  }
  if (names.size() != cats.size())
    throw Error("recognition cv: --class-names gives " + std::to_string(names.size()) +
                " names for " + std::to_string(cats.size()) + " categories");
  std::vector<std::vector<std::string>> sets;
  if (!a.blocks.empty()) sets.push_back(SplitCommas(a.blocks));
  else if (a.no_block_study) sets.push_back(rc::BlockStudySets(table.layout).back());
  else sets = rc::BlockStudySets(table.layout);
  for (const auto& s : sets) rc::SelectBlocks(table, s);  // missing blocks fail before any work
  std::error_code ec;
  fs::create_directories(a.out, ec);
  if (ec) throw Error("recognition cv: cannot create folder " + a.out + ": " + ec.message());
  rc::CvOptions o;
  o.classifier = a.classifier;
  o.folds = a.folds;
  o.repeats = a.repeats;
  o.seed = a.seed;
  const fs::path out(a.out);
  std::ofstream md(out / "summary.md");
  std::ofstream csv(out / "summary.csv");
  md << "# recognition cv: " << a.classifier << ", " << a.folds << "-fold x " << a.repeats
     << " by item\n\nfeatures: " << a.features << " (" << table.Rows() << " samples, layout "
     << table.layout.ToString() << ")\n\n| feature set | D | n | items | accuracy % | 95 % interval |";
  csv << "feature_set,dimension,samples,items,classifier,folds,repeats,mean,ci_low,ci_high";
  for (const auto& n : names) {
    md << " " << n << " |";
    csv << ",acc_" << n;
  }
  md << "\n|---|---|---|---|---|---|";
  for (size_t i = 0; i < names.size(); ++i) md << "---|";
  md << "\n";
  csv << "\n";
  for (const auto& set : sets) {
    const std::string name = rc::BlockSetName(set);
    const rc::CvResult r = rc::RunGroupCv(rc::SelectBlocks(table, set), y, table.items, o, name);
    const std::vector<double> pc = r.PerClassAccuracy();
    spdlog::info("{}: {} {}-fold x {}: accuracy {}% (95% {}-{}), n = {} samples of {} items", name,
                 a.classifier, a.folds, a.repeats, Pct(r.mean), Pct(r.ci_low), Pct(r.ci_high),
                 r.samples, r.items);
    md << "| " << name << " | " << r.dimension << " | " << r.samples << " | " << r.items << " | "
       << Pct(r.mean) << " | " << Pct(r.ci_low) << "-" << Pct(r.ci_high) << " |";
    csv << name << "," << r.dimension << "," << r.samples << "," << r.items << ","
        << a.classifier << "," << a.folds << "," << a.repeats << "," << r.mean << "," << r.ci_low
        << "," << r.ci_high;
    for (double v : pc) {
      md << " " << Pct(v) << " |";
      csv << "," << v;
    }
    md << "\n";
    csv << "\n";
    rc::WriteConfusionCsv((out / ("confusion_" + name + ".csv")).string(), r.confusion, names);
    rc::WriteConfusionPng((out / ("confusion_" + name + ".png")).string(), r.confusion, names,
                          a.classifier + " " + name + ": " + Pct(r.mean) + " % (" +
                              std::to_string(a.folds) + "-fold x " + std::to_string(a.repeats) +
                              ", by item)");
    if (r.probabilistic) {
      // Thesis Fig. 6.10: accuracy within [x - 0.05, x + 0.05) and above x, x = 0.25..0.95.
      std::vector<double> centres;
      for (int i = 0; i <= 14; ++i) centres.push_back(0.25 + 0.05 * i);
      std::ofstream f(out / ("confidence_" + name + ".csv"));
      f << "x,n_in_interval,accuracy_in_interval,n_above,accuracy_above\n";
      for (const rc::ConfidenceBin& b : rc::ConfidenceBins(r.confidence, r.correct, centres, 0.05))
        f << b.centre << "," << b.n_in << ","
          << (b.n_in ? static_cast<double>(b.correct_in) / b.n_in : std::nan("")) << ","
          << b.n_above << ","
          << (b.n_above ? static_cast<double>(b.correct_above) / b.n_above : std::nan("")) << "\n";
    }
  }
  md << "\nEach repeat's accuracy is pooled over its test folds; the interval is mean +- t(0.975, "
        "repeats - 1) x sd / sqrt(repeats). Confusion matrices sum every repeat.\n";
  if (!a.predict.empty()) {
    // Train on every row with the last (fused) set and predict the rows of another file.
    const rc::FeatureTable other = rc::ReadFeatureTable(a.predict, table.layout);
    const auto& set = sets.back();
    auto model = rc::MakeExperimentClassifier(a.classifier);
    model->Train(rc::SelectBlocks(table, set), y);
    const Eigen::MatrixXd s = model->PredictScores(rc::SelectBlocks(other, set));
    std::ofstream f(out / "predictions.csv");
    f << "row,item,category,configuration,predicted";
    for (const auto& n : names) f << ",score_" << n;
    f << "\n";
    for (int i = 0; i < s.rows(); ++i) {
      Eigen::Index best;
      s.row(i).maxCoeff(&best);
      f << i << "," << other.items[i] << "," << other.categories[i] << ","
        << other.configurations[i] << "," << names[best];
      for (int c = 0; c < s.cols(); ++c) f << "," << s(i, c);
      f << "\n";
      spdlog::info("{} row {} (item {}, category {}): predicted {}", a.predict, i, other.items[i],
                   other.categories[i], names[best]);
    }
  }
  if (!md || !csv) throw Error("recognition cv: cannot write the summary in " + a.out);
  spdlog::info("written to {}", a.out);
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

  auto cv = std::make_shared<CvArgs>();
  CLI::App* c = rec->add_subcommand(
      "cv", "cross-validation by item on a feature file: accuracy, confusion, per-block runs");
  c->add_option("--features", cv->features, "feature file (.csv or .npy) with its layout header")
      ->required();
  c->add_option("--classifier", cv->classifier, "svm-linear, svm-rbf, rf, gp, gp-linear")
      ->capture_default_str();
  c->add_option("--folds", cv->folds, "folds (thesis 5.4: 5; 6.6: 2)")->capture_default_str();
  c->add_option("--repeats", cv->repeats, "repeats with seeds seed, seed + 1, ...")
      ->capture_default_str();
  c->add_option("--seed", cv->seed, "seed of the item split")->capture_default_str();
  c->add_option("--blocks", cv->blocks, "one feature set, e.g. lbp,si,tsd (default: per-block study)");
  c->add_flag("--no-block-study", cv->no_block_study, "only the fused set of all blocks");
  c->add_option("--class-names", cv->class_names, "names of the categories in ascending order");
  c->add_option("--predict", cv->predict,
                "train on all rows (fused set) and predict the rows of this feature file");
  c->add_option("--out", cv->out, "output folder")->required();
  c->callback([cv] { RunCv(*cv); });
}

}  // namespace cb::app
