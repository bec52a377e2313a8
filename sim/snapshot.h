#pragma once
// Cloth snapshots: the full cloth state (node positions and velocities, grid topology or the
// garment's pattern mesh, the material, simulated time) in a small versioned binary file with
// a checksum. Format: docs/formats.md, "Cloth snapshot (.snap)".

#include <cstdint>
#include <memory>
#include <string>

#include "sim/cloth_material.h"
#include "sim/cloth_world.h"

namespace cb::sim {

/// Version written by SaveSnapshot; LoadSnapshot reads only this version.
constexpr uint32_t kSnapshotVersion = 1;

/// What a snapshot file holds.
struct Snapshot {
  ClothMaterial material;
  ClothState state;
};

/// Writes the snapshot (bytes fully determined by the inputs: same state, same file). Throws
/// cb::Error naming the file when it cannot be written or the state does not fit the material.
void SaveSnapshot(const std::string& path, const ClothMaterial& material, const ClothState& state);
/// SaveSnapshot(path, world.material(), world.State()).
void SaveSnapshot(const std::string& path, const ClothWorld& world);

/// Reads a snapshot. Throws cb::Error "snapshot FILE: problem" for a missing, truncated,
/// corrupt (checksum), wrong-version or inconsistent file.
Snapshot LoadSnapshot(const std::string& path);
/// LoadSnapshot for the bytes of a snapshot file held in memory; `source` stands for FILE in
/// the messages (LoadSnapshot reads the file and calls this).
Snapshot ParseSnapshot(const std::string& bytes, const std::string& source);

/// Reads a snapshot made with `expected` material; a different material throws cb::Error
/// "snapshot FILE: made with material 'A' (fingerprint ...), expected 'B' (...)"; with
/// patterns each parenthesis adds ", pattern PATTERN_FILE".
ClothState LoadSnapshotFor(const std::string& path, const ClothMaterial& expected);

/// A world continuing the snapshot: same material, the snapshot's state (bit for bit).
std::unique_ptr<ClothWorld> WorldFromSnapshot(const Snapshot& snapshot,
                                              const ClothWorldOptions& options = {});

}  // namespace cb::sim
