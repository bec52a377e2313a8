// The same cloth stepped in MuJoCo's grid composite and in our world (sim/cloth_world.h), in one
// run, with and without self-collision: wall and CPU seconds per simulated second, and their
// ratio (docs/simulation.md "A peer: MuJoCo" explains the set-up and what differs).
// Run: build/benchmarks/speed/sim/mujoco_peer [--steps N] [--repeats R] [--out DIR]
// (--out DIR writes DIR/mujoco_peer.md and DIR/mujoco_peer.json; default results/sim).

#include <mujoco/mujoco.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "sim/cloth_world.h"
#include "sim/crumple.h"

namespace {

constexpr int kNodesX = 27, kNodesY = 23;  // a quarter of the default 54 x 45 nodes
constexpr double kSizeX = 0.5;             // [m] the default cloth's width
constexpr double kMass = 0.08;             // [kg] the default cloth's mass
constexpr double kDropHeight = 0.1;        // [m] flat, above the table

double MedianOf(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double CpuSeconds() {  // this process (both engines step on this thread only)
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

struct Timing {
  double wall = 0, cpu = 0;  // [s] medians over the repeats, for all steps
};

// Wall and CPU seconds of `steps` calls of `step` after `setup` (not timed), medians over
// `repeats`.
Timing TimeSteps(const std::function<void()>& setup, const std::function<void()>& step, int steps,
                 int repeats) {
  std::vector<double> wall, cpu;
  for (int r = 0; r < repeats; ++r) {
    setup();
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = CpuSeconds();
    for (int k = 0; k < steps; ++k) step();
    cpu.push_back(CpuSeconds() - c0);
    wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return {MedianOf(wall), MedianOf(cpu)};
}

// MJCF of the cloth: a flat grid of 27 x 23 spheres (radius half our 8 mm layer distance, so
// that touching layers are as far apart as ours) joined by the composite's tendons, over a
// plane. Contact bits (MuJoCo: two geoms may touch when contype of one & conaffinity of the
// other is non-zero): self-collision on, cloth 1/1, table 1/1; off, cloth contype 2 /
// conaffinity 1 (2 & 1 = 0 between cloth geoms), table conaffinity 3 (the table still meets
// the cloth).
std::string ClothXml(double step, int iterations, const char* solver, bool self_collision) {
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
                step, iterations, solver, self_collision ? 1 : 3, kNodesX, kNodesY, spacing,
                kDropHeight, node_mass, self_collision ? 1 : 2);
  return xml;
}

struct MujocoCloth {
  mjModel* model = nullptr;
  mjData* data = nullptr;
  MujocoCloth(double step, int iterations, const char* solver, bool self_collision) {
    const std::string xml = ClothXml(step, iterations, solver, self_collision);
    mjVFS vfs;
    mj_defaultVFS(&vfs);
    mj_makeEmptyFileVFS(&vfs, "cloth.xml", static_cast<int>(xml.size()));
    std::memcpy(vfs.filedata[mj_findFileVFS(&vfs, "cloth.xml")], xml.data(), xml.size());
    char error[1000] = "";
    model = mj_loadXML("cloth.xml", &vfs, error, sizeof error);
    mj_deleteVFS(&vfs);
    if (!model) {
      std::fprintf(stderr, "mujoco_peer: MuJoCo rejected the cloth model: %s\n", error);
      std::exit(1);
    }
    data = mj_makeData(model);
  }
  ~MujocoCloth() {
    mj_deleteData(data);
    mj_deleteModel(model);
  }
  MujocoCloth(const MujocoCloth&) = delete;
  MujocoCloth& operator=(const MujocoCloth&) = delete;
  void Reset() { mj_resetData(model, data); }
  void Step() { mj_step(model, data); }
  // Puts element body (i, j) at `p[j * kNodesX + i] + lift` (z up) through its slide joints,
  // velocities zero. False when the composite's bodies are not where the grid puts them or are
  // not on slide joints (a MuJoCo version whose grid differs).
  bool SetPositions(const std::vector<Eigen::Vector3f>& p, double lift, double spacing) {
    mj_resetData(model, data);
    // MuJoCo 2.2 lays the grid from -count * spacing / 2 (not centred: half a spacing off), so
    // the first element's position is read, not assumed
    double x0 = 1e300, y0 = 1e300;
    for (int b = 1; b < model->nbody; ++b) {
      x0 = std::min(x0, model->body_pos[3 * b]);
      y0 = std::min(y0, model->body_pos[3 * b + 1]);
    }
    for (int b = 1; b < model->nbody; ++b) {
      const double* pos0 = model->body_pos + 3 * b;
      const long i = std::lround((pos0[0] - x0) / spacing), j = std::lround((pos0[1] - y0) / spacing);
      if (i < 0 || i >= kNodesX || j < 0 || j >= kNodesY || model->body_parentid[b] != 0 ||
          std::abs(pos0[0] - (x0 + i * spacing)) > 1e-6 ||
          std::abs(pos0[1] - (y0 + j * spacing)) > 1e-6) {
        std::fprintf(stderr, "mujoco_peer: body %d at (%g, %g, %g), parent %d: not a grid position\n",
                     b, pos0[0], pos0[1], pos0[2], model->body_parentid[b]);
        return false;
      }
      const Eigen::Vector3f& q = p[j * kNodesX + i];
      const double target[3] = {q.x(), q.y(), q.z() + lift};
      for (int k = 0; k < model->body_jntnum[b]; ++k) {
        const int jn = model->body_jntadr[b] + k;
        if (model->jnt_type[jn] != mjJNT_SLIDE) {
          std::fprintf(stderr, "mujoco_peer: body %d joint %d has type %d, not slide\n", b, k,
                       model->jnt_type[jn]);
          return false;
        }
        const double* ax = model->jnt_axis + 3 * jn;
        double d = 0;
        for (int c = 0; c < 3; ++c) d += (target[c] - pos0[c]) * ax[c];
        data->qpos[model->jnt_qposadr[jn]] = d;
      }
    }
    mj_forward(model, data);
    return true;
  }
  double MeanHeight() const {  // of the element bodies (body 0 is the world)
    double z = 0;
    for (int b = 1; b < model->nbody; ++b) z += data->xpos[3 * b + 2];
    return z / (model->nbody - 1);
  }
};

struct Row {
  std::string engine, solver, self;
  int bodies = 0;
  double ms_step = 0, wall_per_sim = 0, cpu_per_sim = 0, cpu_vs_ours = 0, wall_vs_ours = 0,
         height_mm = 0;
};

}  // namespace

int main(int argc, char** argv) {
  int steps = 480, repeats = 3;
  std::string out_dir = std::string(CB_SOURCE_DIR) + "/results/sim";
  for (int k = 1; k < argc; ++k) {
    const bool has = k + 1 < argc;
    if (!std::strcmp(argv[k], "--steps") && has) {
      steps = std::max(1, std::atoi(argv[++k]));
    } else if (!std::strcmp(argv[k], "--repeats") && has) {
      repeats = std::max(1, std::atoi(argv[++k]));
    } else if (!std::strcmp(argv[k], "--out") && has) {
      out_dir = argv[++k];
    } else {
      std::fprintf(stderr, "usage: mujoco_peer [--steps N] [--repeats R] [--out DIR]\n");
      return 2;
    }
  }
  const cb::sim::ClothWorldOptions defaults;  // our world's default step and iterations
  const double step = defaults.time_step;
  const int iterations = defaults.solver_iterations;
  const double sim_seconds = steps * step;
  char head[512];
  std::snprintf(head, sizeof head,
                "cloth %d x %d nodes, %.2f x %.3f m, %.3f kg, dropped flat from %.2f m onto the "
                "table; %d steps of %.6f s (%.2f s simulated), %d solver iterations; MuJoCo %s; "
                "medians of %d runs",
                kNodesX, kNodesY, kSizeX, kSizeX / (kNodesX - 1) * (kNodesY - 1), kMass,
                kDropHeight, steps, step, sim_seconds, iterations, mj_versionString(), repeats);
  std::vector<Row> rows;
  for (const bool self : {false, true}) {
    cb::sim::ClothMaterial m;  // as deep as MuJoCo's grid (one spacing both ways)
    m.nodes_x = kNodesX;
    m.nodes_y = kNodesY;
    m.mass = kMass;
    m.size_y = kSizeX / (kNodesX - 1) * (kNodesY - 1);
    cb::sim::ClothWorldOptions o = defaults;
    o.self_collision = self ? cb::sim::SelfCollision::kNodeTriangle : cb::sim::SelfCollision::kOff;
    std::unique_ptr<cb::sim::ClothWorld> world;
    const Timing ours =
        TimeSteps([&] { world = std::make_unique<cb::sim::ClothWorld>(m, o, kDropHeight); },
                  [&] { world->Step(1); }, steps, repeats);
    double z = 0;
    for (const auto& p : world->NodePositions()) z += p.z();
    z /= world->NodeCount();
    rows.push_back({"ours (Bullet soft body + our contacts)", self ? "node-triangle" : "-",
                    self ? "on" : "off", world->NodeCount(), 1e3 * ours.wall / steps,
                    ours.wall / sim_seconds, ours.cpu / sim_seconds, 1, 1, 1e3 * z});
    for (const char* solver : {"CG", "PGS", "Newton"}) {
      MujocoCloth cloth(step, iterations, solver, self);
      const Timing t = TimeSteps([&] { cloth.Reset(); }, [&] { cloth.Step(); }, steps, repeats);
      rows.push_back({std::string("MuJoCo ") + mj_versionString() + " grid composite", solver,
                      self ? "on" : "off", cloth.model->nbody - 1, 1e3 * t.wall / steps,
                      t.wall / sim_seconds, t.cpu / sim_seconds, t.cpu / ours.cpu,
                      t.wall / ours.wall, 1e3 * cloth.MeanHeight()});
    }
  }
  // A pile: the same cloth crumpled by two random grasp-lift-drops in our world with node-face
  // contact (seed 1), then stepped from that state in both engines with self-collision on. Our
  // cloth is made as deep as MuJoCo's (one spacing both ways) so that both start from the same
  // node positions with the same rest lengths; MuJoCo's spheres are lifted by their radius less
  // our half thickness so that they start resting on the table, not in it.
  std::string pile_note;
  {
    const double spacing = kSizeX / (kNodesX - 1);
    cb::sim::ClothMaterial m;
    m.nodes_x = kNodesX;
    m.nodes_y = kNodesY;
    m.mass = kMass;
    m.size_y = spacing * (kNodesY - 1);
    cb::sim::ClothWorldOptions o = defaults;
    o.self_collision = cb::sim::SelfCollision::kNodeTriangle;
    cb::sim::ClothWorld maker(m, o, 0.0);
    maker.Step(24);
    cb::sim::CrumpleOptions co;
    co.seed = 1;
    co.drops = 2;
    const cb::sim::CrumpleResult cr = cb::sim::Crumple(&maker, co);
    if (!cr.ok) {
      pile_note = "pile left out: crumpling failed (" + cr.reason + ")";
    } else {
      cb::sim::ClothState pile = maker.State();
      pile.time = 0;
      double zmax = 0;
      for (const auto& p : pile.positions) zmax = std::max(zmax, static_cast<double>(p.z()));
      std::unique_ptr<cb::sim::ClothWorld> world;
      const Timing ours = TimeSteps(
          [&] {
            world = std::make_unique<cb::sim::ClothWorld>(m, o, 0.0);
            world->SetState(pile);
          },
          [&] { world->Step(1); }, steps, repeats);
      double z = 0;
      for (const auto& p : world->NodePositions()) z += p.z();
      z /= world->NodeCount();
      rows.push_back({"ours, from a pile", "node-triangle", "on (pile)", world->NodeCount(),
                      1e3 * ours.wall / steps, ours.wall / sim_seconds, ours.cpu / sim_seconds, 1,
                      1, 1e3 * z});
      const double lift = 0.004 - m.TotalThickness() / 2;
      for (const char* solver : {"CG", "PGS", "Newton"}) {
        MujocoCloth cloth(step, iterations, solver, true);
        if (!cloth.SetPositions(pile.positions, lift, spacing)) {
          pile_note = "pile left out for MuJoCo: its grid bodies are not on slide joints at the "
                      "grid's positions";
          break;
        }
        const Timing t = TimeSteps([&] { cloth.SetPositions(pile.positions, lift, spacing); },
                                   [&] { cloth.Step(); }, steps, repeats);
        rows.push_back({std::string("MuJoCo ") + mj_versionString() + " grid, from the pile",
                        solver, "on (pile)", cloth.model->nbody - 1, 1e3 * t.wall / steps,
                        t.wall / sim_seconds, t.cpu / sim_seconds, t.cpu / ours.cpu,
                        t.wall / ours.wall, 1e3 * cloth.MeanHeight()});
      }
      char b[256];
      std::snprintf(b, sizeof b,
                    "pile: 2 random grasp-lift-drops (seed 1, node-face contact on), highest node "
                    "%.1f mm, layer penetration %.3f (3 mm)",
                    1e3 * zmax, cb::sim::LayerPenetration(m, pile.positions, 0.003));
      if (pile_note.empty()) pile_note = b;
    }
  }
  std::ostringstream md, js;
  md << head << "\n\n| engine | solver / contact | self-collision | bodies | ms per step (wall) | "
     << "wall s per sim s | CPU s per sim s | CPU vs ours | wall vs ours | mean height after "
        "[mm] |\n|---|---|---|---:|---:|---:|---:|---:|---:|---:|\n";
  js << "{\n  \"setup\": \"" << head << "\",\n  \"steps\": " << steps
     << ",\n  \"repeats\": " << repeats << ",\n  \"rows\": [\n";
  char buf[512];
  for (size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    std::snprintf(buf, sizeof buf, "| %s | %s | %s | %d | %.3f | %.3f | %.3f | %.2f | %.2f | %.1f |\n",
                  r.engine.c_str(), r.solver.c_str(), r.self.c_str(), r.bodies, r.ms_step,
                  r.wall_per_sim, r.cpu_per_sim, r.cpu_vs_ours, r.wall_vs_ours, r.height_mm);
    md << buf;
    std::snprintf(buf, sizeof buf,
                  "    {\"engine\": \"%s\", \"solver\": \"%s\", \"self_collision\": \"%s\", "
                  "\"nodes\": %d, \"ms_per_step_wall\": %.4f, \"wall_s_per_sim_s\": %.4f, "
                  "\"cpu_s_per_sim_s\": %.4f, \"cpu_vs_ours\": %.3f, \"wall_vs_ours\": %.3f, "
                  "\"mean_height_mm\": %.2f}%s\n",
                  r.engine.c_str(), r.solver.c_str(), r.self.c_str(), r.bodies, r.ms_step,
                  r.wall_per_sim, r.cpu_per_sim, r.cpu_vs_ours, r.wall_vs_ours, r.height_mm,
                  i + 1 < rows.size() ? "," : "");
    js << buf;
  }
  // the target: ours at least 2x faster per simulated second than MuJoCo's fastest solver,
  // self-collision on (CPU time: the machine may be shared)
  double best_on = 1e300, best_pile = 1e300;
  for (const Row& r : rows) {
    if (r.engine.rfind("MuJoCo", 0) != 0) continue;
    if (r.self == "on") best_on = std::min(best_on, r.cpu_vs_ours);
    if (r.self == "on (pile)") best_pile = std::min(best_pile, r.cpu_vs_ours);
  }
  std::snprintf(buf, sizeof buf,
                "\nSelf-collision on: MuJoCo's fastest solver needs %.2fx our CPU time per "
                "simulated second (target >= 2x: %s).\n",
                best_on, best_on >= 2 ? "met" : "NOT met");
  md << buf;
  if (best_pile < 1e300) {
    std::snprintf(buf, sizeof buf,
                  "From the pile (self-collision on): MuJoCo's fastest solver needs %.2fx our CPU "
                  "time per simulated second.\n",
                  best_pile);
    md << buf;
  }
  md << "\n" << pile_note << "\n";
  js << "  ],\n  \"pile\": \"" << pile_note << "\",\n  \"fastest_mujoco_cpu_vs_ours_pile\": "
     << (best_pile < 1e300 ? best_pile : -1)
     << ",\n  \"fastest_mujoco_cpu_vs_ours_self_collision_on\": " << best_on
     << ",\n  \"target_2x_met\": " << (best_on >= 2 ? "true" : "false") << "\n}\n";
  std::fputs(md.str().c_str(), stdout);
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  std::ofstream(out_dir + "/mujoco_peer.md") << "# MuJoCo peer (benchmarks/speed/sim/mujoco_peer)\n\n"
                                              << md.str();
  std::ofstream(out_dir + "/mujoco_peer.json") << js.str();
  if (!std::ofstream(out_dir + "/mujoco_peer.json", std::ios::app)) {
    std::fprintf(stderr, "mujoco_peer: cannot write %s\n", out_dir.c_str());
    return 1;
  }
  std::printf("wrote %s/mujoco_peer.{md,json}\n", out_dir.c_str());
  return 0;
}
