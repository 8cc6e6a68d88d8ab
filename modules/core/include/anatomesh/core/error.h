// The one error type every anatomesh library throws; the CLI turns it into a message and an exit code.
#pragma once

#include <new>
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

// Runs a reader of the file `name`; running out of memory becomes an Error naming it. A header
// whose counts its contents do not hold asks for more than the machine has, and a bare
// "std::bad_alloc" named no file.
template <class Read>
auto naming_the_file_when_memory_runs_out(const std::string& name, Read&& read) -> decltype(read()) {
  try {
    return read();
  } catch (const std::bad_alloc&) {
    throw Error(name + ": not enough memory to read it (do the counts in its header match its contents?)");
  }
}

}  // namespace anatomesh
