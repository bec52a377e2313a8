#pragma once
// Cell YAML (docs/formats.md, "Cell YAML"): which backend, its arms, camera and backend options.
// The suites set the cloth state themselves; a cell file overrides only the fields it names.

#include <string>

#include "cell/cell_spec.h"

namespace cb::io {

/// Reads `path` into `spec`: the fields present override, absent ones keep `spec`'s values.
/// Relative `urdf` and `camera` paths are taken from the YAML's folder. Throws cb::Error
/// "<file>:<line>: ..." for malformed YAML, an unknown field, a wrong type or an invalid value.
void ReadCellYaml(const std::string& path, CellSpec* spec);

}  // namespace cb::io
