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
  w.Put<uint32_t>(m.nodes_x);
  w.Put<uint32_t>(m.nodes_y);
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
  const std::vector<std::string> errors =
      CheckMaterialYamlText(yaml, path + " (embedded material)", &snap.material);
  if (!errors.empty()) throw Error(pre + "corrupt material: " + errors.front());
  if (snap.material.Fingerprint() != fingerprint)
    throw Error(pre + "corrupt: material fingerprint does not match the embedded material");
  const uint32_t nx = r.Get<uint32_t>("grid size"), ny = r.Get<uint32_t>("grid size");
  if (static_cast<int>(nx) != snap.material.nodes_x ||
      static_cast<int>(ny) != snap.material.nodes_y)
    throw Error(pre + "corrupt: topology " + std::to_string(nx) + " x " + std::to_string(ny) +
                " does not match the material's grid");
  snap.state.time = r.Get<double>("time");
  const uint32_t n = r.Get<uint32_t>("node count");
  if (n != nx * ny)
    throw Error(pre + "corrupt: node count " + std::to_string(n) + " != " + std::to_string(nx) +
                " x " + std::to_string(ny));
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
  if (!(s.material == expected))
    throw Error("snapshot " + path + ": made with material '" + s.material.name +
                "' (fingerprint " + Hex(s.material.Fingerprint()) + "), expected '" +
                expected.name + "' (fingerprint " + Hex(expected.Fingerprint()) + ")");
  return std::move(s.state);
}

std::unique_ptr<ClothWorld> WorldFromSnapshot(const Snapshot& s, const ClothWorldOptions& o) {
  auto w = std::make_unique<ClothWorld>(s.material, o);
  w->SetState(s.state);
  return w;
}

}  // namespace cb::sim
