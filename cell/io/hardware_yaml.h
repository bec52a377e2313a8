#pragma once
// The `hardware:` section of a cell YAML (docs/formats.md "Cell YAML", docs/hardware.md).

#include <yaml-cpp/yaml.h>

#include <string>

#include "cell/hardware_spec.h"

namespace cb::io {

/// Reads `node` (the section's map) of the file `path` into `spec` (fields not given keep their
/// values). Throws cb::Error "path:line: field 'hardware.x': ..." for an unknown field or a
/// value of the wrong kind; the whole spec is checked (HardwareSpec::IsValid) at the end.
void ReadHardwareYaml(const std::string& path, const YAML::Node& node, HardwareSpec* spec);

}  // namespace cb::io
