// stereo_speed: wall and CPU time of MatchStereo (perception/stereo) on random-texture pairs at
// VGA and larger sizes (docs/stereo.md, "Speed"). Targets: <= 100 ms at 640x480 and <= 10 s at
// 4928x3264 on the 2-core machine. The machine may be shared: CPU time is reported too.
#include <CLI/CLI.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include "perception/stereo/matcher.h"

namespace {

double CpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Timing of the stereo matcher"};
  std::vector<std::string> sizes{"640x480", "1280x960", "4928x3264"};
  int repeats = 3;
  int max_dx = 64, max_dy = 0;
  bool hypotheses = true;
  app.add_option("--sizes", sizes, "image sizes WxH");
  app.add_option("--repeats", repeats, "runs per size (the fastest is reported too)");
  app.add_option("--max-dx", max_dx, "horizontal range [0, max_dx] at VGA, scaled with width");
  app.add_option("--max-dy", max_dy, "vertical range +-max_dy");
  app.add_option("--hypotheses", hypotheses, "StereoOptions::neighbour_hypotheses (0/1)");
  CLI11_PARSE(app, argc, argv);

  std::printf("size        range_dx  levels  wall_ms(best)  wall_ms(mean)  cpu_ms(mean)  coverage\n");
  for (const std::string& s : sizes) {
    int w = 0, h = 0;
    if (std::sscanf(s.c_str(), "%dx%d", &w, &h) != 2 || w < 16 || h < 16) {
      std::fprintf(stderr, "stereo_speed: bad size '%s' (expected WxH)\n", s.c_str());
      return 1;
    }
    // a smooth random texture and the same shifted by 8 px per 640 of width
    std::mt19937 rng(1);
    cv::Mat noise(h, w, CV_8U);
    cv::randu(noise, 0, 256);
    cv::Mat tex;
    cv::GaussianBlur(noise, tex, cv::Size(0, 0), 1.5);
    cv::normalize(tex, tex, 0, 255, cv::NORM_MINMAX);
    const int shift = std::max(1, 8 * w / 640);
    cv::Mat right;
    cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, -shift, 0, 1, 0);
    cv::warpAffine(tex, right, m, tex.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
    cb::perception::stereo::StereoOptions o;
    o.max_dx = max_dx * w / 640;
    o.max_dy = max_dy;
    o.neighbour_hypotheses = hypotheses;
    double best = 1e30, sum = 0, cpu = 0, coverage = 0;
    int levels = 0;
    for (int r = 0; r < repeats; ++r) {
      const double c0 = CpuSeconds();
      const auto t0 = std::chrono::steady_clock::now();
      const auto res = cb::perception::stereo::MatchStereo(tex, right, o);
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      cpu += 1000 * (CpuSeconds() - c0);
      best = std::min(best, ms);
      sum += ms;
      coverage = res.Coverage();
      levels = res.levels;
    }
    std::printf("%-11s %8d  %6d  %13.1f  %13.1f  %12.1f  %8.3f\n", s.c_str(), o.max_dx, levels,
                best, sum / repeats, cpu / repeats, coverage);
    std::fflush(stdout);
  }
  return 0;
}
