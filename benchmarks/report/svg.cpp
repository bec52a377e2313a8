#include "benchmarks/report/svg.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "cell/error.h"

extern char** environ;

namespace cb::report {
namespace {

// Fixed two decimals keep the files small and identical from run to run.
std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2f", v);
  return buf;
}

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string StrokeAttrs(const Stroke& s) {
  std::string a = " stroke=\"" + s.color + "\" stroke-width=\"" + Num(s.width) + "\"";
  if (!s.dash.empty()) a += " stroke-dasharray=\"" + s.dash + "\"";
  return a;
}

std::string Points(const std::vector<std::pair<double, double>>& pts) {
  std::string p;
  for (const auto& [x, y] : pts) {
    if (!p.empty()) p += ' ';
    p += Num(x) + "," + Num(y);
  }
  return p;
}

}  // namespace

SvgDocument::SvgDocument(double width, double height) : width_(width), height_(height) {
  Rect(0, 0, width, height, "#ffffff");
}

void SvgDocument::Line(double x1, double y1, double x2, double y2, const Stroke& stroke) {
  body_ += "<line x1=\"" + Num(x1) + "\" y1=\"" + Num(y1) + "\" x2=\"" + Num(x2) + "\" y2=\"" +
           Num(y2) + "\"" + StrokeAttrs(stroke) + "/>\n";
}

void SvgDocument::Polyline(const std::vector<std::pair<double, double>>& points,
                           const Stroke& stroke) {
  if (points.size() < 2) return;
  body_ += "<polyline fill=\"none\" points=\"" + Points(points) + "\"" + StrokeAttrs(stroke) +
           " stroke-linejoin=\"round\"/>\n";
}

void SvgDocument::Rect(double x, double y, double w, double h, const std::string& fill,
                       const Stroke* stroke) {
  body_ += "<rect x=\"" + Num(x) + "\" y=\"" + Num(y) + "\" width=\"" + Num(w) + "\" height=\"" +
           Num(h) + "\" fill=\"" + fill + "\"" + (stroke ? StrokeAttrs(*stroke) : "") + "/>\n";
}

void SvgDocument::Polygon(const std::vector<std::pair<double, double>>& points,
                          const std::string& fill, const Stroke& stroke) {
  body_ += "<polygon fill=\"" + fill + "\" points=\"" + Points(points) + "\"" +
           StrokeAttrs(stroke) + "/>\n";
}

void SvgDocument::Circle(double cx, double cy, double r, const std::string& fill,
                         const Stroke& stroke) {
  body_ += "<circle cx=\"" + Num(cx) + "\" cy=\"" + Num(cy) + "\" r=\"" + Num(r) + "\" fill=\"" +
           fill + "\"" + StrokeAttrs(stroke) + "/>\n";
}

void SvgDocument::Text(double x, double y, const std::string& text, double size,
                       const std::string& anchor, double rotate_deg, bool bold,
                       const std::string& color) {
  body_ += "<text x=\"" + Num(x) + "\" y=\"" + Num(y) + "\" font-size=\"" + Num(size) +
           "\" text-anchor=\"" + anchor + "\" fill=\"" + color + "\"";
  if (bold) body_ += " font-weight=\"bold\"";
  if (rotate_deg != 0) {
    body_ += " transform=\"rotate(" + Num(rotate_deg) + " " + Num(x) + " " + Num(y) + ")\"";
  }
  body_ += '>';  // piecewise: GCC 12 warns falsely (-Wrestrict) on ">" + temporary
  body_ += Escape(text);
  body_ += "</text>\n";
}

void SvgDocument::DrawMarker(Marker marker, double x, double y, double size,
                             const std::string& color, bool filled) {
  const double h = 0.5 * size;
  const Stroke outline{color, 1.0, ""};
  const std::string fill = filled ? color : "none";  // hollow: points beneath stay visible
  switch (marker) {
    case Marker::kNone:
      break;
    case Marker::kCircle:
      Circle(x, y, h, fill, outline);
      break;
    case Marker::kSquare:
      Rect(x - h, y - h, size, size, fill, &outline);
      break;
    case Marker::kTriangle:
      Polygon({{x, y - h * 1.15}, {x - h, y + h * 0.85}, {x + h, y + h * 0.85}}, fill, outline);
      break;
  }
}

std::string SvgDocument::str() const {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" +
         Num(width_) + "\" height=\"" + Num(height_) + "\" viewBox=\"0 0 " + Num(width_) + " " +
         Num(height_) + "\" font-family=\"DejaVu Sans, Arial, sans-serif\">\n" + body_ + "</svg>\n";
}

void SvgDocument::Save(const std::filesystem::path& file) const {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw cb::Error(file.string() + ": cannot write SVG");
  out << str();
  if (!out) throw cb::Error(file.string() + ": write failed");
}

std::vector<double> NiceTicks(double lo, double hi, int target, double min_step) {
  std::vector<double> ticks;
  if (!std::isfinite(lo) || !std::isfinite(hi) || hi <= lo || target < 1) return ticks;
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  step = std::max(step, min_step);
  // k * step carries rounding (3 * 0.2 = 0.6000000000000001): snap to the step's decimals
  const double scale = std::pow(10.0, std::max(0.0, 1.0 - std::floor(std::log10(step))));
  const long long first = static_cast<long long>(std::ceil(lo / step - 1e-9));
  for (long long k = first;; ++k) {
    const double v = std::round(k * step * scale) / scale;
    if (v > hi + 1e-9 * step) break;
    ticks.push_back(v == 0.0 ? 0.0 : v);  // no "-0"
  }
  return ticks;
}

std::string FormatTick(double value) {
  char buf[32];
  for (const char* fmt : {"%.0f", "%.1f", "%.2f"}) {
    std::snprintf(buf, sizeof(buf), fmt, value);
    if (std::fabs(std::strtod(buf, nullptr) - value) <= 1e-9 * std::max(1.0, std::fabs(value))) {
      return buf;
    }
  }
  std::snprintf(buf, sizeof(buf), "%.3g", value);
  return buf;
}

PlotFrame::PlotFrame(SvgDocument* doc, double left, double top, double width, double height,
                     double x_lo, double x_hi, double y_lo, double y_hi)
    : doc_(doc),
      left_(left),
      top_(top),
      width_(width),
      height_(height),
      x_lo_(x_lo),
      x_hi_(x_hi > x_lo ? x_hi : x_lo + 1),
      y_lo_(y_lo),
      y_hi_(y_hi > y_lo ? y_hi : y_lo + 1) {}

double PlotFrame::X(double x) const { return left_ + (x - x_lo_) / (x_hi_ - x_lo_) * width_; }

double PlotFrame::Y(double y) const {
  return top_ + height_ - (y - y_lo_) / (y_hi_ - y_lo_) * height_;
}

void PlotFrame::DrawAxes(const std::string& x_label, const std::string& y_label,
                         const std::string& title, int x_ticks, int y_ticks, double font) {
  const Stroke grid{"#dddddd", 0.7, ""};
  const Stroke axis{"#000000", 1.0, ""};
  for (double t : NiceTicks(x_lo_, x_hi_, x_ticks, min_x_step_)) {
    doc_->Line(X(t), top_, X(t), top_ + height_, grid);
    doc_->Line(X(t), top_ + height_, X(t), top_ + height_ + 4, axis);
    doc_->Text(X(t), top_ + height_ + 5 + font, FormatTick(t), font, "middle");
  }
  for (double t : NiceTicks(y_lo_, y_hi_, y_ticks)) {
    doc_->Line(left_, Y(t), left_ + width_, Y(t), grid);
    doc_->Line(left_ - 4, Y(t), left_, Y(t), axis);
    doc_->Text(left_ - 6, Y(t) + 0.35 * font, FormatTick(t), font, "end");
  }
  doc_->Rect(left_, top_, width_, height_, "none", &axis);
  if (!x_label.empty()) {
    doc_->Text(left_ + 0.5 * width_, top_ + height_ + 2 * font + 10, x_label, font, "middle");
  }
  if (!y_label.empty()) {
    const double x = left_ - 3.2 * font - 4;
    const double y = top_ + 0.5 * height_;
    doc_->Text(x, y, y_label, font, "middle", -90);
  }
  if (!title.empty())
    doc_->Text(left_ + 0.5 * width_, top_ - 6, title, font + 1, "middle", 0, true);
}

void PlotFrame::Series(const std::vector<double>& xs, const std::vector<double>& ys,
                       const Stroke& stroke, Marker marker, double marker_size, bool filled) {
  std::vector<std::pair<double, double>> run;
  const size_t n = std::min(xs.size(), ys.size());
  for (size_t i = 0; i <= n; ++i) {
    const bool ok = i < n && std::isfinite(xs[i]) && std::isfinite(ys[i]);
    if (ok) run.emplace_back(X(xs[i]), Y(ys[i]));
    if (!ok || i == n) {
      if (stroke.width > 0) doc_->Polyline(run, stroke);
      run.clear();
    }
  }
  if (marker == Marker::kNone) return;
  for (size_t i = 0; i < n; ++i) {
    if (std::isfinite(xs[i]) && std::isfinite(ys[i])) {
      doc_->DrawMarker(marker, X(xs[i]), Y(ys[i]), marker_size, stroke.color, filled);
    }
  }
}

std::filesystem::path FindOnPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return {};
  std::string all(path);
  size_t start = 0;
  while (start <= all.size()) {
    size_t end = all.find(':', start);
    if (end == std::string::npos) end = all.size();
    const std::string dir = all.substr(start, end - start);
    if (!dir.empty()) {
      const std::filesystem::path candidate = std::filesystem::path(dir) / name;
      if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    }
    start = end + 1;
  }
  return {};
}

bool RasteriseSvg(const std::filesystem::path& rsvg_convert, const std::filesystem::path& svg,
                  const std::filesystem::path& png, std::string* why) {
  // spawn without a shell, so that no path needs quoting
  std::string exe = rsvg_convert.string();
  std::string flag = "-o";
  std::string out = png.string();
  std::string in = svg.string();
  char* argv[] = {exe.data(), flag.data(), out.data(), in.data(), nullptr};
  pid_t pid = 0;
  if (posix_spawn(&pid, exe.c_str(), nullptr, nullptr, argv, environ) != 0) {
    if (why) *why = "cannot start " + exe;
    return false;
  }
  int status = 0;
  if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    if (why) *why = exe + " failed on " + in;
    return false;
  }
  return true;
}

}  // namespace cb::report
