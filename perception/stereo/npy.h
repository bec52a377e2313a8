#pragma once
// Readers of NumPy's .npy arrays and .npz archives (a ZIP of .npy members, stored or DEFLATE
// compressed), for ground-truth disparity maps such as Middlebury 2014's (docs/stereo.md).
// Format: NumPy's "NEP 1" .npy description (magic, version, little-endian header length, a
// Python-literal dict with 'descr', 'fortran_order', 'shape'); ZIP: PKWARE APPNOTE 4.3.

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace cb::perception::stereo {

/// Parses a .npy image held in memory: a 1-D or 2-D C-ordered array of little-endian
/// float32/float64/uint8/uint16/int16/int32 ('<f4', '<f8', '|u1', '<u2', '<i2', '<i4') becomes
/// a cv::Mat (1-D as one row) of the matching type. `source` names the data in errors.
/// Throws cb::Error naming the source and the problem (bad magic, unsupported dtype or order,
/// more than two dimensions, truncated data).
cv::Mat ParseNpy(const std::vector<std::uint8_t>& bytes, const std::string& source);

/// Reads a .npy file. Throws cb::Error naming the file when it cannot be read or parsed.
cv::Mat ReadNpy(const std::string& path);

/// Reads the member `member` (e.g. "arr_0.npy"; empty = the only member) of a .npz file.
/// Throws cb::Error naming the file when it is unreadable, not a ZIP, has no such member,
/// uses an unsupported compression (only stored and DEFLATE), or a CRC check fails.
cv::Mat ReadNpz(const std::string& path, const std::string& member = "");

}  // namespace cb::perception::stereo
