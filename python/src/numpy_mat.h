#pragma once
// cv::Mat <-> numpy for the Python module (docs/python.md, "Arrays"): images leave as views of
// the cv::Mat's memory (no copy; the array keeps the pixels alive), and enter as checked copies
// (a wrong dtype is a TypeError, a wrong shape a ValueError, both naming the argument).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <opencv2/core.hpp>

namespace cb::python {

namespace py = pybind11;

/// A read-only numpy view of `mat` (CV_32F -> float32, CV_8U -> uint8, CV_64F -> float64;
/// 2-D for one channel, H x W x C otherwise); None for an empty mat. With `reverse_channels`
/// the channel axis is walked backwards (BGR memory seen as RGB, still without a copy).
py::object MatView(const cv::Mat& mat, bool reverse_channels = false);

/// A copy of a 2-D numpy array of dtype `want` (CV_32F or CV_8U) as a cv::Mat. Throws
/// py::type_error for a non-array or another dtype, py::value_error for another number of
/// dimensions; `name` and `what` (e.g. "metres, NaN = no data") go into the message.
cv::Mat MatFromArray(py::handle object, int want, const char* name, const char* what);

/// A copy of an H x W x 3 uint8 RGB array as a CV_8UC3 BGR cv::Mat (the Frame convention).
cv::Mat BgrFromRgbArray(py::handle object, const char* name);

}  // namespace cb::python
