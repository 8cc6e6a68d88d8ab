// The one error type every anatomesh library throws; the CLI turns it into a message and an exit code.
#pragma once

#include <stdexcept>
#include <string>

namespace anatomesh {

// What went wrong, phrased for a user: it names the file, config key or mesh
// element involved (e.g. "surface.stl: triangle 17 references vertex 900, but
// the file has 512 vertices").
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace anatomesh
