#pragma once
// DepthNoise: what a frame's depth sensor says about the error of its depth (docs/sensors.md).
// The ideal renderer's frames carry the zero model; a noisy sensor (sim/sensors/, a real
// Kinect-like camera) fills it, and perception sets its thresholds from it.

#include <cmath>
#include <string>

namespace cb {

/// Axial depth error of a structured-light / stereo sensor as a function of the depth z [m]:
///   sigma_z(z) = axial_offset + axial_quadratic (z - axial_reference)^2   (Nguyen et al. 2012)
///   quantisation step(z) = z^2 disparity_step / (f b)                 (Khoshelham and Elberink
///                                                                      2012, disparity d = f b / z)
/// All zero: noise-free (the ideal renderer, exact to ~1e-6 relative, docs/rendering.md).
struct DepthNoise {
  double axial_offset = 0;     ///< [m]
  double axial_quadratic = 0;  ///< [1/m]
  double axial_reference = 0;  ///< [m]
  /// [m px] f b: focal length [px] times projector-camera baseline [m]; 0 = no quantisation.
  double focal_baseline = 0;
  double disparity_step = 0;   ///< [px] disparity quantum (1/8 px for the Kinect / Xtion)

  /// A Kinect / Xtion-class sensor of focal length `fx` [px]: Nguyen, Izadi and Lovell 2012
  /// (0.0012 m + 0.0019 (z - 0.4)^2), baseline 0.075 m and 1/8 px disparity steps (Khoshelham
  /// and Elberink 2012). sim/sensors/xtion.h simulates the same constants (docs/sensors.md).
  static DepthNoise Kinect(double fx) {
    DepthNoise n;
    n.axial_offset = 0.0012;
    n.axial_quadratic = 0.0019;
    n.axial_reference = 0.4;
    n.focal_baseline = fx * 0.075;
    n.disparity_step = 0.125;
    return n;
  }
  /// True when the model says nothing (every coefficient 0).
  bool None() const {
    return axial_offset == 0 && axial_quadratic == 0 && (focal_baseline == 0 || disparity_step == 0);
  }
  /// [m] standard deviation of the random axial error at depth z (fronto-parallel surface).
  double AxialSigma(double z) const {
    return axial_offset + axial_quadratic * (z - axial_reference) * (z - axial_reference);
  }
  /// [m] depth step between neighbouring quantised disparities at depth z (0 = none).
  double QuantisationStep(double z) const {
    return focal_baseline > 0 ? z * z * disparity_step / focal_baseline : 0.0;
  }
  /// [m] total standard deviation: the random part and the quantisation's uniform error (step^2
  /// / 12, Sheppard's correction) added in quadrature.
  double TotalSigma(double z) const {
    const double s = AxialSigma(z), q = QuantisationStep(z);
    return std::sqrt(s * s + q * q / 12.0);
  }
  /// True when every coefficient is finite and non-negative.
  bool IsValid(std::string* why) const {
    const double v[] = {axial_offset, axial_quadratic, axial_reference, focal_baseline,
                        disparity_step};
    for (double x : v)
      if (!(std::isfinite(x) && x >= 0)) {
        if (why) *why = "depth noise model: coefficients must be finite and >= 0";
        return false;
      }
    return true;
  }
};

}  // namespace cb
