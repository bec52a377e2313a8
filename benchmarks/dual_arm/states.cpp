#include "benchmarks/dual_arm/states.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "cell/error.h"

namespace cb::bench {
namespace fs = std::filesystem;
namespace {
constexpr double kPi = 3.14159265358979323846;
}

bool SingleWrinkleOptions::IsValid(std::string* why) const {
  if (!(height > 0 && width > 0 && std::isfinite(height) && std::isfinite(width))) {
    if (why) *why = "height and width must be positive";
    return false;
  }
  return settle.IsValid(why);
}

std::vector<double> Benchmark8Angles() {
  std::vector<double> a;
  for (int k = 0; k < 8; ++k) a.push_back((-45.0 + k * 90.0 / 7.0) * kPi / 180.0);
  return a;
}

std::vector<Eigen::Vector3f> LayOverBump(const std::vector<Eigen::Vector3f>& flat, double angle,
                                         const SingleWrinkleOptions& o) {
  // the raised-cosine profile h(x) = H/2 (1 + cos(2 pi x / W)) on |x| <= W/2, its arc length
  // L(x) tabulated from the ridge outwards
  constexpr int kSamples = 4000;
  const double half = 0.5 * o.width;
  std::vector<double> xs(kSamples + 1), ls(kSamples + 1, 0.0);
  auto h = [&](double x) { return 0.5 * o.height * (1 + std::cos(2 * kPi * x / o.width)); };
  for (int i = 0; i <= kSamples; ++i) {
    xs[i] = half * i / kSamples;
    if (i > 0) ls[i] = ls[i - 1] + std::hypot(xs[i] - xs[i - 1], h(xs[i]) - h(xs[i - 1]));
  }
  const double excess = ls.back() - half;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : flat) c += p.cast<double>();
  c /= std::max<size_t>(1, flat.size());
  const Eigen::Vector2d dir(std::cos(angle), std::sin(angle));
  const Eigen::Vector2d nrm(-dir.y(), dir.x());
  std::vector<Eigen::Vector3f> out(flat.size());
  for (size_t k = 0; k < flat.size(); ++k) {
    const Eigen::Vector3d p = flat[k].cast<double>();
    const Eigen::Vector2d r = p.head<2>() - c.head<2>();
    const double along = r.dot(dir), s = r.dot(nrm);
    const double a = std::abs(s), sign = s < 0 ? -1.0 : 1.0;
    double x = 0, z = 0;
    if (a >= ls.back()) {
      x = a - excess;
    } else {
      const auto it = std::lower_bound(ls.begin(), ls.end(), a);
      const size_t i = std::max<size_t>(1, it - ls.begin());
      const double t = (a - ls[i - 1]) / std::max(1e-15, ls[i] - ls[i - 1]);
      x = xs[i - 1] + t * (xs[i] - xs[i - 1]);
      z = h(x);
    }
    const Eigen::Vector2d q = c.head<2>() + along * dir + sign * x * nrm;
    out[k] = Eigen::Vector3f(static_cast<float>(q.x()), static_cast<float>(q.y()),
                             static_cast<float>(p.z() + z));
  }
  return out;
}

sim::Snapshot MakeSingleWrinkle(const sim::ClothMaterial& material, double angle,
                                const SingleWrinkleOptions& options,
                                const sim::ClothWorldOptions& world_options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error("single-wrinkle state: " + why);
  sim::ClothWorld world(material, world_options, 0.0);
  sim::ClothHealth health;
  world.Settle(options.settle, &health);
  if (!health.ok) throw Error("single-wrinkle state: flat cloth: " + health.reason);
  sim::ClothState s = world.State();
  // the bump along the cloth's own x axis (grid rows): laid diagonally to the grid, bumps of
  // 2.5-4 cm relaxed completely in our cloth model at -45 and -32 deg (measured), so the
  // wrinkle is made along the grid and the settled cloth is then turned by the angle
  s.positions = LayOverBump(s.positions, 0.0, options);
  for (auto& v : s.velocities) v.setZero();
  world.SetState(s);
  world.Settle(options.settle, &health);
  if (!health.ok)
    throw Error("single-wrinkle state at " + std::to_string(angle * 180 / kPi) +
                " deg: " + health.reason);
  s = world.State();
  Perturbation turn;
  turn.max_rotation = 0.0;
  turn.max_shift = 0.0;
  PerturbState(&s, &turn);  // zero perturbation: only zeroes the velocities
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& q : s.positions) c += q.head<2>().cast<double>();
  c /= std::max<size_t>(1, s.positions.size());
  const double cs = std::cos(angle), sn = std::sin(angle);
  for (auto& q : s.positions) {
    const Eigen::Vector2d r = q.head<2>().cast<double>() - c;
    q.x() = static_cast<float>(c.x() + cs * r.x() - sn * r.y());
    q.y() = static_cast<float>(c.y() + sn * r.x() + cs * r.y());
  }
  world.SetState(s);
  sim::SettleOptions brief = options.settle;
  brief.max_time = 0.5;  // a turned resting cloth is still at rest: a short check suffices
  world.Settle(brief, &health);
  if (!health.ok)
    throw Error("single-wrinkle state at " + std::to_string(angle * 180 / kPi) +
                " deg (turned): " + health.reason);
  return {material, world.State()};
}

sim::CrumpleOptions TowelCrumpleOptions(uint64_t seed) {
  sim::CrumpleOptions o;
  o.seed = seed;
  o.drops = 5;  // the thesis's most (Fig. 3.10: 1-5)
  // lifts below the towel's half size and short sideways moves: the towel is wrinkled and
  // partly folded but stays spread, as the towels of Fig. 4.10 (not piled). Measured on seeds
  // 101-110: 4 drops left one towel already flat by the 0.5 cm rule; 5 drops of 6-14 cm lifts
  // and 5-14 cm moves piled them (visible area 25-53 % of the flat towel).
  o.lift = sim::CrumpleLift::kRange;
  o.lift_min = 0.04;
  o.lift_max = 0.10;
  o.sideways_min = 0.03;
  o.sideways_max = 0.10;
  return o;
}

sim::Snapshot MakeTowelState(const sim::ClothMaterial& material, uint64_t seed,
                             const sim::ClothWorldOptions& world_options) {
  sim::ClothWorld world(material, world_options, 0.0);
  const sim::CrumpleResult r = sim::Crumple(&world, TowelCrumpleOptions(seed));
  if (!r.ok) throw Error("towel state seed " + std::to_string(seed) + ": " + r.reason);
  return {material, world.State()};
}

uint64_t RepeatSeed(int state_index, int repeat) {
  return static_cast<uint64_t>(state_index) * 1000u + static_cast<uint64_t>(repeat);
}

nlohmann::json WriteDualArmStates(const std::string& suite, const std::string& dir,
                                  const sim::ClothMaterial& material) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(dir + ": cannot create folder: " + ec.message());
  nlohmann::json m = {{"format", "clothbench dual-arm states manifest"},
                      {"suite", suite},
                      {"material", material.name},
                      {"snapshot_version", sim::kSnapshotVersion},
                      {"states", nlohmann::json::array()}};
  if (suite == "benchmark8") {
    const SingleWrinkleOptions o;
    m["generator"] = {{"kind", "single_wrinkle_bump"},
                      {"height", o.height},
                      {"width", o.width},
                      {"settle_max_time", o.settle.max_time},
                      {"angle_convention",
                       "ridge direction from world +x (the robot's left-right axis), "
                       "counter-clockwise seen from above"}};
    int k = 0;
    for (double a : Benchmark8Angles()) {
      ++k;
      const std::string file = "wrinkle" + std::to_string(k) + ".snap";
      const sim::Snapshot s = MakeSingleWrinkle(material, a, o);
      sim::SaveSnapshot((fs::path(dir) / file).string(), s.material, s.state);
      m["states"].push_back({{"name", "exp" + std::to_string(k)},
                             {"file", file},
                             {"angle_deg", a * 180.0 / kPi}});
    }
  } else if (suite == "towels" || suite == "towels-tuning") {
    const sim::CrumpleOptions o = TowelCrumpleOptions(0);
    m["generator"] = {{"kind", "crumple"},
                      {"drops", o.drops},
                      {"lift", {o.lift_min, o.lift_max}},
                      {"sideways", {o.sideways_min, o.sideways_max}},
                      {"recentre", o.recentre}};
    // Evaluation towels are seeds 101-130; constants chosen by running the suite (pull gain,
    // lean) are chosen on the tuning towels, seeds 901-908, which no evaluation run uses.
    const bool tuning = suite == "towels-tuning";
    for (int k = 1; k <= (tuning ? 8 : 30); ++k) {
      const std::string file = "towel" + std::to_string(k) + ".snap";
      const uint64_t seed = (tuning ? 900 : 100) + k;
      const sim::Snapshot s = MakeTowelState(material, seed);
      sim::SaveSnapshot((fs::path(dir) / file).string(), s.material, s.state);
      m["states"].push_back({{"name", "towel" + std::to_string(k)}, {"file", file},
                             {"seed", seed}});
    }
  } else {
    throw Error("unknown dual-arm state suite '" + suite +
                "' (expected benchmark8, towels or towels-tuning)");
  }
  std::ofstream(fs::path(dir) / "manifest.json") << m.dump(2) << "\n";
  return m;
}

}  // namespace cb::bench
