#include "sim/snapshot.h"

#include <bit>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include "cell/error.h"

namespace cb::sim {
namespace {

constexpr char kMagic[8] = {'C', 'B', 'S', 'N', 'A', 'P', '\r', '\n'};
// magic (8) + version (4) + total length (8)
constexpr size_t kPrefix = 8 + 4 + 8;
constexpr size_t kChecksumBytes = 8;

uint64_t Fnv1a(const char* p, size_t n) {
  uint64_t h = 1469598103934665603ull;  // FNV-1a 64 offset basis
  for (size_t k = 0; k < n; ++k) h = (h ^ static_cast<unsigned char>(p[k])) * 1099511628211ull;
  return h;
}

// Little-endian writer (the project's platforms are little-endian; checked at compile time).
static_assert(std::endian::native == std::endian::little, "snapshot I/O assumes little-endian");

class Writer {
 public:
  template <typename T>
  void Put(const T& v) {
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void PutBytes(const std::string& s) {
    Put<uint32_t>(static_cast<uint32_t>(s.size()));
    bytes_.append(s);
  }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

class Reader {
 public:
  Reader(const std::string& b, std::string path) : b_(b), path_(std::move(path)) {}
  template <typename T>
  T Get(const char* what) {
    Need(sizeof(T), what);
    T v;
    std::memcpy(&v, b_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::string GetBytes(const char* what) {
    const uint32_t n = Get<uint32_t>(what);
    Need(n, what);
    std::string s = b_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  void Need(size_t n, const char* what) const {
    if (pos_ + n > b_.size() - kChecksumBytes)
      throw Error("snapshot " + path_ + ": corrupt: " + what + " runs past the end of the data");
  }
  size_t pos() const { return pos_; }

 private:
  const std::string& b_;
  std::string path_;
  size_t pos_ = kPrefix;
};

std::string Hex(uint64_t v) {
  char buf[20];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

}  // namespace

void SaveSnapshot(const std::string& path, const ClothMaterial& m, const ClothState& s) {
  const size_t n = m.NodeCount();
  if (s.positions.size() != n || s.velocities.size() != n)
    throw Error("snapshot " + path + ": state has " + std::to_string(s.positions.size()) +
                " nodes, material '" + m.name + "' has " + std::to_string(n));
  Writer w;
  w.bytes().append(kMagic, sizeof(kMagic));
  w.Put<uint32_t>(kSnapshotVersion);
  w.Put<uint64_t>(0);  // total length, patched below
  w.Put<uint64_t>(m.Fingerprint());
  w.PutBytes(MaterialToYaml(m));
  if (m.pattern_mesh) {
    // pattern topology: marker 0 (no grid has 0 nodes along x), then the mesh itself, so the
    // snapshot continues without the pattern file and cannot load into another garment
    const GarmentPattern& g = *m.pattern_mesh;
    w.Put<uint32_t>(0);
    w.Put<uint32_t>(static_cast<uint32_t>(g.vertices.size()));
    w.Put<uint32_t>(static_cast<uint32_t>(g.triangles.size()));
    for (const auto& v : g.vertices) w.Put(v.x()), w.Put(v.y());
    for (const auto& t : g.triangles) w.Put(t[0]), w.Put(t[1]), w.Put(t[2]);
  } else {
    w.Put<uint32_t>(m.nodes_x);
    w.Put<uint32_t>(m.nodes_y);
  }
  w.Put<double>(s.time);
  w.Put<uint32_t>(static_cast<uint32_t>(n));
  for (const auto& p : s.positions) w.Put(p.x()), w.Put(p.y()), w.Put(p.z());
  for (const auto& v : s.velocities) w.Put(v.x()), w.Put(v.y()), w.Put(v.z());
  std::string& b = w.bytes();
  const uint64_t total = b.size() + kChecksumBytes;
  std::memcpy(b.data() + 12, &total, sizeof(total));
  const uint64_t sum = Fnv1a(b.data(), b.size());
  w.Put(sum);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw Error("snapshot " + path + ": cannot open for writing");
  out.write(b.data(), static_cast<std::streamsize>(b.size()));
  if (!out) throw Error("snapshot " + path + ": write failed");
}

void SaveSnapshot(const std::string& path, const ClothWorld& world) {
  SaveSnapshot(path, world.material(), world.State());
}

Snapshot LoadSnapshot(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("snapshot " + path + ": cannot open file");
  const std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return ParseSnapshot(b, path);
}

Snapshot ParseSnapshot(const std::string& b, const std::string& path) {
  const std::string pre = "snapshot " + path + ": ";
  if (b.size() < 8 || std::memcmp(b.data(), kMagic, 8) != 0)
    throw Error(pre + "not a clothbench snapshot (bad magic)");
  if (b.size() < kPrefix + kChecksumBytes)
    throw Error(pre + "truncated: " + std::to_string(b.size()) + " bytes, too short for a header");
  uint32_t version;
  std::memcpy(&version, b.data() + 8, 4);
  if (version != kSnapshotVersion)
    throw Error(pre + "unsupported format version " + std::to_string(version) + " (expected " +
                std::to_string(kSnapshotVersion) + ")");
  uint64_t total;
  std::memcpy(&total, b.data() + 12, 8);
  if (b.size() < total)
    throw Error(pre + "truncated: " + std::to_string(b.size()) + " bytes, header says " +
                std::to_string(total));
  if (b.size() > total)
    throw Error(pre + "corrupt: " + std::to_string(b.size()) + " bytes, header says " +
                std::to_string(total));
  uint64_t stored;
  std::memcpy(&stored, b.data() + b.size() - kChecksumBytes, 8);
  const uint64_t actual = Fnv1a(b.data(), b.size() - kChecksumBytes);
  if (stored != actual)
    throw Error(pre + "corrupt: checksum mismatch (stored " + Hex(stored) + ", computed " +
                Hex(actual) + ")");

  Reader r(b, path);
  Snapshot snap;
  const uint64_t fingerprint = r.Get<uint64_t>("material fingerprint");
  const std::string yaml = r.GetBytes("material");
  MaterialYamlOptions yo;
  yo.load_pattern = false;  // the mesh follows in the topology record
  const std::vector<std::string> errors =
      CheckMaterialYamlText(yaml, path + " (embedded material)", &snap.material, yo);
  if (!errors.empty()) throw Error(pre + "corrupt material: " + errors.front());
  const uint32_t nx = r.Get<uint32_t>("grid size"), ny = r.Get<uint32_t>("grid size");
  uint32_t expected_nodes = nx * ny;
  if (!snap.material.pattern.empty()) {
    if (nx != 0)
      throw Error(pre + "corrupt: a pattern material ('" + snap.material.pattern +
                  "') needs a pattern topology record");
    const uint32_t nv = ny, nt = r.Get<uint32_t>("triangle count");
    r.Need(size_t{nv} * 2 * sizeof(double) + size_t{nt} * 3 * sizeof(uint32_t), "pattern");
    auto g = std::make_shared<GarmentPattern>();
    g->vertices.resize(nv);
    for (auto& v : g->vertices) v.x() = r.Get<double>("pattern"), v.y() = r.Get<double>("pattern");
    g->triangles.resize(nt);
    for (auto& t : g->triangles)
      for (auto& i : t) i = r.Get<uint32_t>("pattern");
    const std::string problem = CheckPattern(*g);
    if (!problem.empty()) throw Error(pre + "corrupt pattern: " + problem);
    snap.material.pattern_mesh = std::move(g);
    std::string why;
    if (!snap.material.IsValid(&why)) throw Error(pre + "corrupt material: " + why);
    expected_nodes = nv;
  } else if (static_cast<int>(nx) != snap.material.nodes_x ||
             static_cast<int>(ny) != snap.material.nodes_y) {
    throw Error(pre + "corrupt: topology " + std::to_string(nx) + " x " + std::to_string(ny) +
                " does not match the material's grid");
  }
  if (snap.material.Fingerprint() != fingerprint)
    throw Error(pre + "corrupt: material fingerprint does not match the embedded material");
  snap.state.time = r.Get<double>("time");
  const uint32_t n = r.Get<uint32_t>("node count");
  if (n != expected_nodes)
    throw Error(pre + "corrupt: node count " + std::to_string(n) + " != " +
                (snap.material.pattern_mesh ? std::to_string(expected_nodes) + " pattern vertices"
                                            : std::to_string(nx) + " x " + std::to_string(ny)));
  r.Need(size_t{n} * 6 * sizeof(float), "node data");
  snap.state.positions.resize(n);
  snap.state.velocities.resize(n);
  for (auto& p : snap.state.positions)
    for (int c = 0; c < 3; ++c) p[c] = r.Get<float>("positions");
  for (auto& v : snap.state.velocities)
    for (int c = 0; c < 3; ++c) v[c] = r.Get<float>("velocities");
  if (r.pos() != b.size() - kChecksumBytes)
    throw Error(pre + "corrupt: unexpected bytes after the node data");
  return snap;
}

ClothState LoadSnapshotFor(const std::string& path, const ClothMaterial& expected) {
  Snapshot s = LoadSnapshot(path);
  auto pattern = [](const ClothMaterial& m) {
    return m.pattern_mesh ? ", pattern " + m.pattern : std::string();
  };
  if (!(s.material == expected))
    throw Error("snapshot " + path + ": made with material '" + s.material.name +
                "' (fingerprint " + Hex(s.material.Fingerprint()) + pattern(s.material) +
                "), expected '" + expected.name + "' (fingerprint " + Hex(expected.Fingerprint()) +
                pattern(expected) + ")");
  return std::move(s.state);
}

std::unique_ptr<ClothWorld> WorldFromSnapshot(const Snapshot& s, const ClothWorldOptions& o) {
  auto w = std::make_unique<ClothWorld>(s.material, o);
  w->SetState(s.state);
  return w;
}

}  // namespace cb::sim
