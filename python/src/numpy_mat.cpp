#include "numpy_mat.h"

#include <cstring>
#include <string>
#include <vector>

namespace cb::python {
namespace {

py::dtype DtypeOf(int depth) {
  switch (depth) {
    case CV_32F:
      return py::dtype::of<float>();
    case CV_64F:
      return py::dtype::of<double>();
    case CV_8U:
      return py::dtype::of<uint8_t>();
    case CV_16U:
      return py::dtype::of<uint16_t>();
    case CV_32S:
      return py::dtype::of<int32_t>();
    default:
      throw py::type_error("cv::Mat depth " + std::to_string(depth) + " has no numpy view");
  }
}

const char* DtypeName(int depth) { return depth == CV_32F ? "float32" : "uint8"; }

py::array CheckedArray(py::handle object, int want, const char* name, const char* what, int ndim) {
  if (!py::isinstance<py::array>(object))
    throw py::type_error(std::string(name) + ": expected a numpy array (" + DtypeName(want) + ", " +
                         what + "), got " +
                         py::str(py::type::handle_of(object).attr("__name__")).cast<std::string>());
  py::array a = py::reinterpret_borrow<py::array>(object);
  const py::dtype need = want == CV_32F ? py::dtype::of<float>() : py::dtype::of<uint8_t>();
  if (!a.dtype().is(need))
    throw py::type_error(std::string(name) + ": expected dtype " + DtypeName(want) + " (" + what +
                         "), got " + py::str(a.dtype()).cast<std::string>());
  if (a.ndim() != ndim) {
    std::string shape;
    for (py::ssize_t k = 0; k < a.ndim(); ++k)
      shape += (k ? ", " : "") + std::to_string(a.shape(k));
    throw py::value_error(std::string(name) + ": expected a " + std::to_string(ndim) +
                          "-D array (" + (ndim == 2 ? "height x width" : "height x width x 3") +
                          "), got shape (" + shape + ")");
  }
  return a;
}

}  // namespace

py::object MatView(const cv::Mat& mat, bool reverse_channels) {
  if (mat.empty()) return py::none();
  auto* keep =
      new cv::Mat(mat);  // shares the pixels (reference counted), frees them with the array
  py::capsule owner(keep, [](void* p) { delete static_cast<cv::Mat*>(p); });
  const py::ssize_t elem = static_cast<py::ssize_t>(mat.elemSize1());
  const int channels = mat.channels();
  std::vector<py::ssize_t> shape = {mat.rows, mat.cols};
  std::vector<py::ssize_t> strides = {static_cast<py::ssize_t>(mat.step[0]),
                                      static_cast<py::ssize_t>(mat.elemSize())};
  uchar* data = mat.data;
  if (channels > 1) {
    shape.push_back(channels);
    if (reverse_channels) {
      strides.push_back(-elem);
      data += elem * (channels - 1);
    } else {
      strides.push_back(elem);
    }
  }
  py::array a(DtypeOf(mat.depth()), shape, strides, data, owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

cv::Mat MatFromArray(py::handle object, int want, const char* name, const char* what) {
  py::array a = CheckedArray(object, want, name, what, 2);
  const int rows = static_cast<int>(a.shape(0)), cols = static_cast<int>(a.shape(1));
  cv::Mat m(rows, cols, want);
  // ensure a C-contiguous block (a copy only when the input is strided)
  py::array c = py::array::ensure(a, py::array::c_style);
  if (rows > 0 && cols > 0) std::memcpy(m.data, c.data(), m.total() * m.elemSize());
  return m;
}

cv::Mat BgrFromRgbArray(py::handle object, const char* name) {
  py::array a = CheckedArray(object, CV_8U, name, "RGB", 3);
  if (a.shape(2) != 3)
    throw py::value_error(std::string(name) + ": expected 3 channels (RGB), got " +
                          std::to_string(a.shape(2)));
  const int rows = static_cast<int>(a.shape(0)), cols = static_cast<int>(a.shape(1));
  py::array c = py::array::ensure(a, py::array::c_style);
  const auto* src = static_cast<const uint8_t*>(c.data());
  cv::Mat m(rows, cols, CV_8UC3);
  for (int v = 0; v < rows; ++v) {
    auto* dst = m.ptr<uint8_t>(v);
    for (int u = 0; u < cols; ++u, src += 3, dst += 3) {
      dst[0] = src[2];
      dst[1] = src[1];
      dst[2] = src[0];
    }
  }
  return m;
}

}  // namespace cb::python
