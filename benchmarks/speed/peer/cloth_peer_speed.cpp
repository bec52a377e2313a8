// The same cloth stepped in MuJoCo's grid composite and in our world (sim/cloth_world.h), in one
// run, with and without self-collision: wall time per step and per simulated second, and their
// ratio (docs/simulation.md "A peer: MuJoCo" explains the set-up and what differs).
// Run: build/benchmarks/speed/peer/cloth_peer_speed [--steps N] [--repeats R]

#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sim/cloth_world.h"

namespace {

constexpr int kNodesX = 27, kNodesY = 23;  // the issue's 27 x 23 nodes (a quarter of 54 x 45)
constexpr double kSizeX = 0.5;             // [m] the default cloth's width
constexpr double kMass = 0.08;             // [kg] the default cloth's mass
constexpr double kStep = 1.0 / 240.0;      // [s] our fixed step
constexpr int kIterations = 10;            // our default solver iterations
constexpr double kDropHeight = 0.1;        // [m] flat, above the table

double MedianOf(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Wall seconds of `steps` calls of `step` after `setup`, median over `repeats`.
double TimeSteps(const std::function<void()>& setup, const std::function<void()>& step,
                 int steps, int repeats) {
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    setup();
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < steps; ++k) step();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return MedianOf(t);
}

// MJCF of the cloth: a flat grid of 27 x 23 spheres (radius half our layer distance, 8 mm, so
// that touching layers are as far apart as ours) joined by the composite's tendons, over a
// plane. Self-collision off: the cloth's geoms collide with the table only (contype 2 against
// conaffinity 1 between cloth geoms never match).
std::string ClothXml(const char* solver, bool self_collision) {
  const double spacing = kSizeX / (kNodesX - 1);
  const double node_mass = kMass / (kNodesX * kNodesY);
  char xml[2048];
  std::snprintf(xml, sizeof xml, R"(<mujoco model="peer cloth">
  <option timestep="%.17g" iterations="%d" solver="%s"/>
  <size nconmax="4000" njmax="8000" nstack="50000000"/>
  <worldbody>
    <geom name="table" type="plane" size="2 2 0.01" contype="1" conaffinity="%d"/>
    <composite type="grid" count="%d %d 1" spacing="%.17g" offset="0 0 %.17g">
      <geom size="0.004" mass="%.17g" contype="%d" conaffinity="1"/>
    </composite>
  </worldbody>
</mujoco>)",
                kStep, kIterations, solver, self_collision ? 1 : 3, kNodesX, kNodesY, spacing,
                kDropHeight, node_mass, self_collision ? 1 : 2);
  return xml;
}

struct MujocoCloth {
  mjModel* model = nullptr;
  mjData* data = nullptr;
  MujocoCloth(const char* solver, bool self_collision) {
    const std::string xml = ClothXml(solver, self_collision);
    mjVFS vfs;
    mj_defaultVFS(&vfs);
    mj_makeEmptyFileVFS(&vfs, "cloth.xml", static_cast<int>(xml.size()));
    std::memcpy(vfs.filedata[mj_findFileVFS(&vfs, "cloth.xml")], xml.data(), xml.size());
    char error[1000] = "";
    model = mj_loadXML("cloth.xml", &vfs, error, sizeof error);
    mj_deleteVFS(&vfs);
    if (!model) {
      std::fprintf(stderr, "cloth_peer_speed: MuJoCo rejected the cloth model: %s\n", error);
      std::exit(1);
    }
    data = mj_makeData(model);
  }
  ~MujocoCloth() {
    mj_deleteData(data);
    mj_deleteModel(model);
  }
  void Reset() { mj_resetData(model, data); }
  void Step() { mj_step(model, data); }
  double MeanHeight() const {  // of the element bodies (body 0 is the world)
    double z = 0;
    for (int b = 1; b < model->nbody; ++b) z += data->xpos[3 * b + 2];
    return z / (model->nbody - 1);
  }
};

}  // namespace

int main(int argc, char** argv) {
  int steps = 480, repeats = 3;
  for (int k = 1; k + 1 < argc; k += 2) {
    if (!std::strcmp(argv[k], "--steps")) steps = std::max(1, std::atoi(argv[k + 1]));
    if (!std::strcmp(argv[k], "--repeats")) repeats = std::max(1, std::atoi(argv[k + 1]));
  }
  const double sim_seconds = steps * kStep;
  std::printf("cloth %d x %d nodes, %.2f x %.3f m, %.3f kg, dropped flat from %.2f m; %d steps "
              "of %.5f s (%.2f s simulated), %d solver iterations; median of %d runs\n\n",
              kNodesX, kNodesY, kSizeX, kSizeX / (kNodesX - 1) * (kNodesY - 1), kMass,
              kDropHeight, steps, kStep, sim_seconds, kIterations, repeats);
  std::printf("| engine | self-collision | ms per step | wall s per simulated s | vs ours | mean "
              "height after [mm] |\n|---|---|---:|---:|---:|---:|\n");
  for (const bool self : {false, true}) {
    cb::sim::ClothMaterial m;
    m.nodes_x = kNodesX;
    m.nodes_y = kNodesY;
    m.mass = kMass;
    cb::sim::ClothWorldOptions o;
    o.time_step = kStep;
    o.solver_iterations = kIterations;
    o.self_collision = self ? cb::sim::SelfCollision::kNodeNode : cb::sim::SelfCollision::kOff;
    std::unique_ptr<cb::sim::ClothWorld> world;
    const double ours = TimeSteps([&] { world = std::make_unique<cb::sim::ClothWorld>(m, o, kDropHeight); },
                                  [&] { world->Step(1); }, steps, repeats);
    double z = 0;
    for (const auto& p : world->NodePositions()) z += p.z();
    z /= world->NodeCount();
    std::printf("| ours (Bullet soft body + our contacts) | %s | %.3f | %.3f | 1 | %.1f |\n",
                self ? "on" : "off", 1e3 * ours / steps, ours / sim_seconds, 1e3 * z);
    for (const char* solver : {"CG", "PGS", "Newton"}) {
      MujocoCloth cloth(solver, self);
      const double t = TimeSteps([&] { cloth.Reset(); }, [&] { cloth.Step(); }, steps, repeats);
      std::printf("| MuJoCo %s grid composite (%s) | %s | %.3f | %.3f | %.2fx slower | %.1f |\n",
                  mj_versionString(), solver, self ? "on" : "off", 1e3 * t / steps, t / sim_seconds,
                  t / ours, 1e3 * cloth.MeanHeight());
    }
  }
  return 0;
}
