// The perception core (docs/python.md, "Perception"): parse(frame, method=...) -> wrinkles,
// triplets, grasp candidates, flatness, and on request the intermediate maps as arrays.
// The parse runs without the GIL.

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "numpy_mat.h"

namespace cb::python {
namespace {

using perception::Flatness;
using perception::GraspCandidate;
using perception::Parse;
using perception::Triplet;
using perception::Wrinkle;

template <int N>
Eigen::Matrix<double, Eigen::Dynamic, N, Eigen::RowMajor> Rows(
    const std::vector<Eigen::Matrix<double, N, 1>>& points) {
  Eigen::Matrix<double, Eigen::Dynamic, N, Eigen::RowMajor> a(points.size(), N);
  for (size_t i = 0; i < points.size(); ++i) a.row(i) = points[i].transpose();
  return a;
}

py::dict Maps(const Parse& p) {
  py::dict d;
  auto put = [&d](const char* name, const cv::Mat& mat) {
    if (!mat.empty()) d[name] = MatView(mat);
  };
  const auto& s = p.surface;
  put("valid", s.valid);
  put("depth", s.depth);
  put("height", s.height);
  put("fx", s.fx);
  put("fy", s.fy);
  put("fxx", s.fxx);
  put("fyy", s.fyy);
  put("fxy", s.fxy);
  put("mean_curvature", s.mean_curvature);
  put("gaussian_curvature", s.gaussian_curvature);
  put("k_max", s.k_max);
  put("k_min", s.k_min);
  put("k_max_direction", s.k_max_direction);
  put("shape_index", s.shape_index);
  put("shape_type", s.shape_type);
  put("ridges", s.ridges);
  put("contours", s.contours);
  const auto& c = p.clustering;
  put("clustering_feature", c.feature);
  put("clustering_wrinkle_pixels", c.wrinkle_pixels);
  put("clustering_labels", c.labels);
  return d;
}

py::dict Timings(const perception::ParseTimings& t) {
  py::dict d;
  d["surface_ms"] = t.surface_ms;
  d["wrinkles_ms"] = t.wrinkles_ms;
  d["grasps_ms"] = t.grasps_ms;
  d["flatness_ms"] = t.flatness_ms;
  d["total_ms"] = t.total_ms;
  return d;
}

}  // namespace

void BindPerception(py::module_& m) {
  py::class_<Triplet>(m, "Triplet", "Ridge point and its two contour points (thesis Def. 3)")
      .def_readonly("ridge_px", &Triplet::ridge_px)
      .def_readonly("contour_a_px", &Triplet::contour_a_px)
      .def_readonly("contour_b_px", &Triplet::contour_b_px)
      .def_readonly("ridge", &Triplet::ridge, "camera frame [m]")
      .def_readonly("contour_a", &Triplet::contour_a)
      .def_readonly("contour_b", &Triplet::contour_b)
      .def_readonly("height", &Triplet::height, "[m]")
      .def_readonly("width", &Triplet::width, "[m]")
      .def_readonly("geodesic", &Triplet::geodesic, "[m]");
  py::class_<Wrinkle>(m, "Wrinkle", "One detected wrinkle (metric: metres, camera frame)")
      .def_property_readonly(
          "polyline_px", [](const Wrinkle& w) { return Rows<2>(w.polyline_px); }, "N x 2 [px]")
      .def_property_readonly(
          "polyline", [](const Wrinkle& w) { return Rows<3>(w.polyline); },
          "N x 3 camera frame [m]")
      .def_readonly("end_a_px", &Wrinkle::end_a_px)
      .def_readonly("end_b_px", &Wrinkle::end_b_px)
      .def_readonly("centre_px", &Wrinkle::centre_px)
      .def_readonly("direction_px", &Wrinkle::direction_px)
      .def_readonly("length", &Wrinkle::length, "[m]")
      .def_readonly("mean_width", &Wrinkle::mean_width, "[m] Eq. 4.3")
      .def_readonly("mean_height", &Wrinkle::mean_height, "[m] Eq. 4.3")
      .def_readonly("score", &Wrinkle::score, "Eq. 3.9: ln(length mm x height mm)")
      .def_readonly("volume", &Wrinkle::volume, "[m^3] Eq. 4.6")
      .def_readonly("flattening_distance", &Wrinkle::flattening_distance, "[m] Eq. 4.7")
      .def_readonly("pixel_count", &Wrinkle::pixel_count)
      .def_readonly("fit_rmse_px", &Wrinkle::fit_rmse_px)
      .def_readonly("triplets", &Wrinkle::triplets);
  py::class_<GraspCandidate>(m, "GraspCandidate", "Thesis 4.4.4 / 4.5.1")
      .def_readonly("px", &GraspCandidate::px)
      .def_readonly("position", &GraspCandidate::position, "camera frame [m]")
      .def_readonly("normal", &GraspCandidate::normal)
      .def_readonly("gripper_rotation", &GraspCandidate::gripper_rotation, "[rad]")
      .def_readonly("height", &GraspCandidate::height, "[m]")
      .def_readonly("width", &GraspCandidate::width, "[m]")
      .def_readonly("flatness", &GraspCandidate::flatness)
      .def_readonly("wrinkle_index", &GraspCandidate::wrinkle_index)
      .def_readonly("height_rank", &GraspCandidate::height_rank)
      .def_readonly("flatness_rank", &GraspCandidate::flatness_rank);
  py::class_<Flatness>(m, "Flatness", "Global and local flatness (thesis 3.6-3.7, Eq. 4.6)")
      .def_readonly("global_instability", &Flatness::global_instability, "[nats]")
      .def_readonly("global_percent", &Flatness::global_percent)
      .def_readonly("local_volume", &Flatness::local_volume, "[m^3]")
      .def_readonly("local_log_volume", &Flatness::local_log_volume)
      .def_readonly("local_percent", &Flatness::local_percent)
      .def_readonly("visible_area", &Flatness::visible_area, "[m^2]")
      .def_readonly("coverage", &Flatness::coverage)
      .def_readonly("windows", &Flatness::windows)
      .def_readonly("cloth_pixels", &Flatness::cloth_pixels)
      .def("summary", &Flatness::Summary);
  py::class_<Parse, ParsePtr>(m, "Parse", "Everything one parse produced")
      .def_property_readonly("method",
                             [](const Parse& p) { return perception::ParseMethodName(p.method); })
      .def_readonly("wrinkles", &Parse::wrinkles, "largest first")
      .def_readonly("grasps", &Parse::grasps, "geometry only")
      .def_readonly("flatness", &Parse::flatness)
      .def_property_readonly("timings", [](const Parse& p) { return Timings(p.timings); })
      .def_property_readonly("maps", &Maps,
                             "Intermediate maps (parse(..., maps=True)) as read-only arrays: "
                             "curvatures [1/m], shape_index, shape_type, ridges, contours, ...")
      .def(
          "to_json", [](const Parse& p, int indent) { return perception::ParseToJson(p, indent); },
          py::arg("indent") = 2, "The parse JSON of docs/formats.md (as clothbench parse --json)")
      .def("summary", &Parse::Summary);

  m.def(
      "parse",
      [](const Frame& frame, const std::string& method, bool maps, bool grasps, bool flatness) {
        perception::ParseOptions opt;
        opt.method = MethodFromName(method);
        opt.keep_maps = maps;
        opt.compute_grasps = grasps;
        opt.compute_flatness = flatness;
        const Frame f = frame;  // shallow: the pixels stay shared, the struct is ours
        auto result = std::make_shared<Parse>();
        {
          py::gil_scoped_release release;
          *result = perception::ParseFrame(f, opt);
        }
        return result;
      },
      py::arg("frame"), py::arg("method") = "geometry", py::arg("maps") = false,
      py::arg("grasps") = true, py::arg("flatness") = true,
      "Parses a frame with 'geometry' (thesis 3.5/4.4) or 'clustering' (3.4); the default "
      "options are the thesis's (as clothbench parse)");
}

}  // namespace cb::python
