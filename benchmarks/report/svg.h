#pragma once
// A small SVG writer for the report plots (lines, markers, text, axes with ticks), so that the
// reports need no plotting dependency. Coordinates are SVG pixels, y down; PlotFrame maps data
// coordinates (y up) into a rectangle. Output is deterministic text (fixed 2-decimal numbers).

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace cb::report {

/// How a line is drawn.
struct Stroke {
  std::string color = "#000000";  ///< any SVG colour
  double width = 1.0;             ///< [px]
  std::string dash;               ///< SVG stroke-dasharray, "" = solid (e.g. "6,4")
};

/// Point markers of plotted series.
enum class Marker { kNone, kCircle, kTriangle, kSquare };

/// An SVG document built element by element.
class SvgDocument {
 public:
  /// An empty white canvas of the given size [px].
  SvgDocument(double width, double height);

  /// Straight segment.
  void Line(double x1, double y1, double x2, double y2, const Stroke& stroke);
  /// Open polyline through the points (skipped when fewer than 2).
  void Polyline(const std::vector<std::pair<double, double>>& points, const Stroke& stroke);
  /// Rectangle; `fill` "none" for an outline only; `stroke` may be null for no outline.
  void Rect(double x, double y, double w, double h, const std::string& fill,
            const Stroke* stroke = nullptr);
  /// Closed polygon.
  void Polygon(const std::vector<std::pair<double, double>>& points, const std::string& fill,
               const Stroke& stroke);
  /// Circle.
  void Circle(double cx, double cy, double r, const std::string& fill, const Stroke& stroke);
  /// Text at (x, y) (baseline); anchor "start", "middle" or "end"; rotated by `rotate_deg`
  /// about its anchor point. The text is XML-escaped.
  void Text(double x, double y, const std::string& text, double size = 12,
            const std::string& anchor = "start", double rotate_deg = 0, bool bold = false,
            const std::string& color = "#000000");
  /// A marker of the given shape centred at (x, y), `size` = its width [px].
  void DrawMarker(Marker marker, double x, double y, double size, const std::string& color,
                  bool filled = true);

  /// The whole document as text.
  std::string str() const;
  /// Writes the document; throws cb::Error naming the file when it cannot be written.
  void Save(const std::filesystem::path& file) const;

 private:
  double width_;
  double height_;
  std::string body_;
};

/// About `target` evenly spaced round ticks (steps 1, 2 or 5 x 10^k, at least `min_step`)
/// covering [lo, hi].
std::vector<double> NiceTicks(double lo, double hi, int target, double min_step = 0);

/// A tick label: the shortest of "%.0f", "%.1f", "%.2f", "%.3g" that is exact enough.
std::string FormatTick(double value);

/// A plot rectangle with linear data axes.
class PlotFrame {
 public:
  /// The rectangle (left, top, width, height) [px] shows data x in [x_lo, x_hi] and
  /// y in [y_lo, y_hi] (y up).
  PlotFrame(SvgDocument* doc, double left, double top, double width, double height, double x_lo,
            double x_hi, double y_lo, double y_hi);
  /// Pixel x of data x.
  double X(double x) const;
  /// Pixel y of data y.
  double Y(double y) const;
  /// Smallest x tick step (1 for iteration counts, so that no tick is fractional).
  void SetMinXTickStep(double step) { min_x_step_ = step; }
  /// Frame, grid lines, ticks with labels, axis labels and a title above the frame.
  void DrawAxes(const std::string& x_label, const std::string& y_label, const std::string& title,
                int x_ticks = 6, int y_ticks = 5, double font = 11);
  /// A data series: line (unless stroke.width <= 0) and markers; NaN points break the line.
  void Series(const std::vector<double>& xs, const std::vector<double>& ys, const Stroke& stroke,
              Marker marker = Marker::kNone, double marker_size = 5, bool filled = true);

 private:
  SvgDocument* doc_;
  double left_, top_, width_, height_;
  double x_lo_, x_hi_, y_lo_, y_hi_;
  double min_x_step_ = 0;
};

/// Full path of an executable found on $PATH, or empty.
std::filesystem::path FindOnPath(const std::string& name);

/// Converts an SVG to PNG with `rsvg_convert` (a path from FindOnPath("rsvg-convert")).
/// Returns false (and *why) when the converter fails.
bool RasteriseSvg(const std::filesystem::path& rsvg_convert, const std::filesystem::path& svg,
                  const std::filesystem::path& png, std::string* why);

}  // namespace cb::report
