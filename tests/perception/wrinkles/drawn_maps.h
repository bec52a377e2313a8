#pragma once
// Small drawn maps for the wrinkle-stage tests: one character per pixel, one string per row.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "perception/surface/surface_maps.h"

namespace cb::perception::testing {

/// CV_8U map, 255 where the character is one of `on`, 0 elsewhere.
inline cv::Mat DrawMask(const std::vector<std::string>& rows, const std::string& on = "#") {
  cv::Mat m =
      cv::Mat::zeros(static_cast<int>(rows.size()), static_cast<int>(rows[0].size()), CV_8U);
  for (int v = 0; v < m.rows; ++v)
    for (int u = 0; u < m.cols; ++u)
      if (on.find(rows[v][u]) != std::string::npos) m.at<uint8_t>(v, u) = 255;
  return m;
}

/// CV_8U ShapeType map: 'R' ridge, 'D' dome, 'U' rut, 'C' cap, 'S' saddle, 'T' trough, anything
/// else none.
inline cv::Mat DrawShapeTypes(const std::vector<std::string>& rows) {
  cv::Mat m(static_cast<int>(rows.size()), static_cast<int>(rows[0].size()), CV_8U,
            cv::Scalar(static_cast<int>(ShapeType::kNone)));
  for (int v = 0; v < m.rows; ++v) {
    for (int u = 0; u < m.cols; ++u) {
      ShapeType t = ShapeType::kNone;
      switch (rows[v][u]) {
        case 'R':
          t = ShapeType::kRidge;
          break;
        case 'D':
          t = ShapeType::kDome;
          break;
        case 'U':
          t = ShapeType::kRut;
          break;
        case 'C':
          t = ShapeType::kCap;
          break;
        case 'S':
          t = ShapeType::kSaddle;
          break;
        case 'T':
          t = ShapeType::kTrough;
          break;
        default:
          break;
      }
      m.at<uint8_t>(v, u) = static_cast<uint8_t>(t);
    }
  }
  return m;
}

}  // namespace cb::perception::testing
