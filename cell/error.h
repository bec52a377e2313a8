#pragma once
// cb::Error: the one exception type thrown at the project's edges (files, config, devices).

#include <stdexcept>
#include <string>

namespace cb {

/// Thrown with a message that names the file (or device), the field and what was expected.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace cb
