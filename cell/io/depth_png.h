#pragma once
// Depth and mask images on disk: 16-bit PNG in millimetres (0 = no data), 8-bit mask PNG.

#include <opencv2/core.hpp>
#include <string>

namespace cb::io {

/// Writes CV_32F depth [m] as a 16-bit PNG in millimetres, rounded; NaN, <= 0 and values beyond
/// 65.535 m become 0 (no data). Throws cb::Error naming the file when it cannot be written.
void WriteDepthPng16(const std::string& path, const cv::Mat& depth_m);
/// Reads a 16-bit PNG in millimetres into CV_32F metres with NaN for 0. Throws cb::Error naming
/// the file when it is missing, not a PNG (signature), unreadable or not single-channel 16-bit.
cv::Mat ReadDepthPng16(const std::string& path);

/// Writes a CV_8U mask (any non-zero = cloth) as an 8-bit PNG with values 0 / 255.
void WriteMaskPng(const std::string& path, const cv::Mat& mask);
/// Reads an 8-bit PNG mask; any non-zero pixel becomes 255. Throws cb::Error naming the file
/// when it is missing, not a PNG (signature), unreadable or not single-channel 8-bit.
cv::Mat ReadMaskPng(const std::string& path);

}  // namespace cb::io
