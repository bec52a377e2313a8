#pragma once
// Feature files: one row per depth map, "item, category, configuration, values...", with the
// layout (block names and dimensions) in the header so a reader can refuse a mismatch.
//
//   CSV:  # clothbench-features 1 layout=lbp:174,si:9,tsd:100,bsp:256
//         item,category,configuration,lbp_0,...,lbp_173,si_0,...,bsp_255
//         7,1,3,0.0123,...
//   NPY:  F.npy     float64 array n x (3 + D) (NumPy format 1.0, C order): item, category,
//                   configuration, then the values
//         F.npy.header   the CSV's two header lines (layout and column names)

#include <string>
#include <vector>

#include <Eigen/Core>

#include "perception/recognition/features/features.h"

namespace cb::perception::recognition {

/// The rows of a feature file.
struct FeatureTable {
  FeatureLayout layout;
  std::vector<int> items, categories, configurations;
  Eigen::MatrixXd values;  ///< rows x layout.Dimension()
  int Rows() const { return static_cast<int>(items.size()); }
};

/// The column names: item, category, configuration, then <block>_<index> for every value.
std::vector<std::string> FeatureColumns(const FeatureLayout& layout);

/// Writes `table` as CSV (path ending in .csv) or NPY (.npy, plus path + ".header"). Throws
/// cb::Error naming the file on another extension, inconsistent sizes or an I/O failure.
void WriteFeatureTable(const std::string& path, const FeatureTable& table);

/// Reads a file written by WriteFeatureTable. If `expected` has blocks, the file's layout must
/// equal it: otherwise cb::Error naming the file, the file's layout and the expected one. Also
/// throws naming the file (and line) on a missing header, wrong column names, a short or
/// non-numeric row, or non-finite values.
FeatureTable ReadFeatureTable(const std::string& path, const FeatureLayout& expected = {});

}  // namespace cb::perception::recognition
