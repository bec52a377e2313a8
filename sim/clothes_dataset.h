#pragma once
// A simulated clothes dataset in the layout of the thesis's CloPeMa clothes dataset (thesis
// 5.4.1; perception/recognition/features/dataset.h reads it):
//
//   DIR/NN/clothes_N_capture_M_{rgb,depth,mask}.png   depth 16-bit in 0.1 mm, 0 = no data
//   DIR/items.json                                     every item's category, size, cut, material
//
// Five categories (thesis 5.4.1): 01 t-shirt, 02 shirt, 03 sweater, 04 jeans, 05 towel. Every
// item is a single-sheet flat pattern (sim/garment_pattern.h, docs/simulation.md "Garments")
// whose outline, size and material are drawn from the seed within its category; configurations
// 1..M-1 are random crumples of it (sim/crumple.h), configuration M is the item laid flat.
// docs/recognition.md, "Simulated dataset".

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sim/cloth_material.h"

namespace cb::sim {

/// The five categories in folder order 01..05 (thesis Tables 5.1-6.2).
const std::vector<std::string>& ClothesCategories();

/// Cut of a top (t-shirt, shirt, sweater) laid flat, collar at +y [m, degrees].
struct TopCut {
  double body_width = 0.5;      ///< [m] across the chest
  double body_length = 0.65;    ///< [m] collar point to hem
  double armhole = 0.2;         ///< [m] shoulder line to armpit
  double sleeve_length = 0.2;   ///< [m] along the underarm seam
  double cuff_width = 0.14;     ///< [m] across the sleeve end
  double sleeve_angle = 30.0;   ///< [deg] of the sleeve below horizontal
  double neck_width = 0.18;     ///< [m]
  double neck_depth = 0.04;     ///< [m] front neck drop
  bool collar = false;          ///< shirt: pointed collar tips and a placket notch in the outline
  double tail = 0.0;            ///< [m] shirt tail: the hem's centre this much below its sides
  double hem_band = 0.0;        ///< [m] sweater: ribbed hem band drawn in by 8 % of the width
};

/// Cut of jeans laid flat with the legs slightly apart, waist at +y [m, degrees].
struct JeansCut {
  double waist_width = 0.42;  ///< [m]
  double length = 1.0;        ///< [m] waist to hem
  double rise = 0.28;         ///< [m] waist to crotch
  double hem_width = 0.2;     ///< [m] across a leg's hem
  double leg_gap = 26.0;      ///< [deg] opening between the legs at the crotch
};

/// Counter-clockwise outlines [m], centred on their bounding box. Throw cb::Error when the
/// cut is outside its sane range (a self-intersecting outline).
std::vector<Eigen::Vector2d> TopOutline(const TopCut& cut);
std::vector<Eigen::Vector2d> JeansOutline(const JeansCut& cut);
std::vector<Eigen::Vector2d> TowelOutline(double size_x, double size_y);

/// One item of the dataset: what items.json records.
struct ClothesItem {
  int id = 0;                ///< N: 1.. over the whole dataset
  int category = 0;          ///< NN: 1..5 (ClothesCategories()[category - 1])
  std::string category_name;
  double scale = 1.0;        ///< size factor applied to the category's base cut
  TopCut top;                ///< t-shirt, shirt, sweater
  JeansCut jeans;            ///< jeans
  double towel_x = 0.5, towel_y = 0.5;  ///< [m] towel
  double areal_density = 0.16;  ///< [kg/m^2] per layer
  int layers = 2;
  double thickness = 0.0015;  ///< [m] per layer
  double bending = 0.05;      ///< kLST
  double spacing = 0.025;     ///< [m] node spacing of the mesh
  std::vector<Eigen::Vector2d> outline;  ///< [m]
};

/// Options of the dataset (clothbench dataset make).
struct ClothesDatasetOptions {
  std::string out;                    ///< DIR
  std::string xtion_out;              ///< optional second DIR: the same states through the Xtion
  bool xtion = false;                 ///< --sensor xtion: DIR gets the Xtion depth
  std::vector<std::string> categories = ClothesCategories();  ///< a subset, in any order
  int items = 10;                     ///< per category (thesis: 10)
  int configs = 21;                   ///< per item, the last flat (thesis: 21)
  uint64_t seed = 1;
  double spacing = 0.025;             ///< [m] node spacing: 2.5 cm keeps a sample cheap
  int max_drops = 2;                  ///< crumple drops per configuration, 1..max_drops
  double camera_height = 1.5;         ///< [m] VGA Xtion-like camera straight down
  bool IsValid(std::string* why) const;
};

/// Progress of one sample: index, total, its base path, whether it was skipped (complete
/// already) and its cost [s wall].
using DatasetProgress =
    std::function<void(int index, int total, const std::string& name, bool skipped, double seconds)>;

/// The items of the dataset, drawn from options.seed (the same for any resume).
std::vector<ClothesItem> MakeClothesItems(const ClothesDatasetOptions& options);

/// The material of an item (its pattern meshed at item.spacing).
ClothMaterial ItemMaterial(const ClothesItem& item);

struct ClothesDatasetStats {
  int written = 0, skipped = 0;
  double seconds_written = 0.0;  ///< wall time spent on the written samples
};

/// Writes the dataset: items.json, then every sample not already complete (its three PNGs
/// present), each file through a temporary name and a rename. Deterministic: a sample depends
/// only on (seed, item, configuration). Throws cb::Error for invalid options, a folder that
/// cannot be written, or a failed simulation (naming the sample).
ClothesDatasetStats MakeClothesDataset(const ClothesDatasetOptions& options,
                                       const DatasetProgress& progress = {});

}  // namespace cb::sim

namespace cb::sim {

/// Options of ImportDepthMap: a depth map of a garment on a table without a mask (e.g. the CTU
/// spread-garments maps, millimetres) turned into one capture of the dataset layout.
struct ImportDepthOptions {
  double units = 0.001;        ///< [m] per unit of the input PNG (1 mm; the layout's is 0.1 mm)
  double plane_inlier = 0.004; ///< [m] RANSAC inlier band of the table plane
  double above = 0.004;        ///< [m] a garment pixel is at least this far above the plane
                               ///< (4 mm: 8 mm lost the flat legs of the CTU pants map)
  int iterations = 500;        ///< RANSAC samples (fixed seed: deterministic)
};

/// Reads a 16-bit depth PNG, fits the table plane (RANSAC on the back-projected points with the
/// dataset's NominalCamera intrinsics, then least squares on the inliers), masks the largest
/// connected region more than `above` over it (holes filled) and writes
/// DIR/NN/clothes_N_capture_M_{depth,mask}.png (depth in 0.1 mm). Returns the mask's pixel
/// count. Throws cb::Error naming the file when it is not a 16-bit PNG or no plane is found.
int ImportDepthMap(const std::string& depth_png, const std::string& dir, int category, int item,
                   int configuration, const ImportDepthOptions& options = {});

}  // namespace cb::sim
