#pragma once
// The clothes-dataset layout of thesis 5.4.1 (CloPeMa clothes dataset, University of Glasgow):
//
//   DIR/NN/clothes_N_capture_M_rgb.png     colour image (optional here, depth-only features)
//   DIR/NN/clothes_N_capture_M_depth.png   16-bit depth in 0.1 mm units, 0 = no data
//   DIR/NN/clothes_N_capture_M_mask.png    8-bit mask, non-zero = the garment
//
// NN (a folder of digits) is taken as the category label, N as the clothing item's id and M as
// the configuration (capture) number.

#include <string>
#include <vector>

#include "cell/frame.h"

namespace cb::perception::recognition {

/// One capture of the dataset.
struct DatasetSample {
  std::string folder;      ///< NN
  int category = 0;        ///< NN as a number
  int item = 0;            ///< N
  int configuration = 0;   ///< M
  std::string depth_path;  ///< .../clothes_N_capture_M_depth.png
  std::string mask_path;   ///< .../clothes_N_capture_M_mask.png
  std::string rgb_path;    ///< "" when there is no colour image
};

/// Lists the captures under `dir`, sorted by (category, item, configuration). Throws cb::Error
/// naming the path when `dir` is missing, holds no NN folder or no capture, when a depth map has
/// no mask or a mask / colour image has no depth map, or a clothes_* file does not match the
/// pattern.
std::vector<DatasetSample> ListDataset(const std::string& dir);

/// The dataset's depth-map PNG (16-bit, 0.1 mm units, 0 = no data) as CV_32F metres with NaN
/// for no data. Throws cb::Error naming the file when it is missing or not a 16-bit PNG.
cv::Mat ReadDatasetDepth(const std::string& path);

/// The nominal camera of a w x h dataset depth map: the Kinect-like VGA intrinsics of
/// CameraModel (fx = fy = 570.3 px at 640 px width) scaled with the width, principal point at
/// the centre. The dataset ships no intrinsics; features use it only for metric curvatures.
CameraModel NominalCamera(int width, int height);

/// Reads one capture's depth and mask into a Frame with NominalCamera of the image size. Throws cb::Error naming the files when their sizes differ or the
/// mask is empty (no garment pixel).
Frame LoadDatasetFrame(const std::string& depth_path, const std::string& mask_path);

}  // namespace cb::perception::recognition
