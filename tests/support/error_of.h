#pragma once
// ErrorOf(f): the message of the cb::Error that f() throws, "" if it throws none; for tests that
// check what an error names.
#include <string>

#include "cell/error.h"

namespace cb::testing {

template <class F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace cb::testing
