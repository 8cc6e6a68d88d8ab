// Atomic file replacement: write beside the target under a unique temporary name, then rename.
#include "anatomesh/mesh_io/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <system_error>

#include "anatomesh/core/error.h"

namespace anatomesh {
namespace {

// Unique within the process (counter) and across processes (pid, clock), so concurrent
// writers of the same target never share a temporary.  The name keeps the target's extension
// last because VTK's writers and some tools look at it.
std::filesystem::path temporary_name(const std::filesystem::path& path) {
  static std::atomic<unsigned long> counter{0};
  const auto ticks = std::chrono::steady_clock::now().time_since_epoch().count();
  const std::string unique = std::to_string(::getpid()) + "-" + std::to_string(counter++) + "-" +
                             std::to_string(static_cast<unsigned long long>(ticks) % 1000000007ULL);
  const std::string stem = path.stem().string();
  return path.parent_path() / ("." + stem + ".tmp-" + unique + path.extension().string());
}

}  // namespace

void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(const std::filesystem::path& temporary)>& write) {
  if (path.filename().empty()) throw Error(path.string() + ": not a file name");
  const std::filesystem::path folder = path.parent_path().empty() ? "." : path.parent_path();
  std::error_code folder_error;
  if (!std::filesystem::is_directory(folder, folder_error)) {
    throw Error(path.string() + ": the folder " + folder.string() + " does not exist");
  }
  const std::filesystem::path temporary = temporary_name(path);
  try {
    write(temporary);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
  std::error_code error;
  if (!std::filesystem::exists(temporary, error)) {
    throw Error(path.string() + ": the writer produced no file");
  }
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw Error(path.string() + ": cannot move the finished file into place: " + error.message());
  }
}

}  // namespace anatomesh
