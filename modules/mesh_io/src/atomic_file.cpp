// Atomic file replacement: write beside the target under a unique temporary name, then rename.
#include "anatomesh/mesh_io/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <string>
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

void require_writable_folder(const std::filesystem::path& path) {
  if (path.filename().empty()) throw Error(path.string() + ": not a file name");
  const std::filesystem::path folder = path.parent_path().empty() ? "." : path.parent_path();
  std::error_code folder_error;
  if (!std::filesystem::is_directory(folder, folder_error)) {
    throw Error(path.string() + ": the folder " + folder.string() + " does not exist");
  }
  std::error_code kind_error;
  if (std::filesystem::is_directory(path, kind_error)) throw Error(path.string() + ": is a folder, not a file name");
  if (::access(folder.c_str(), W_OK) != 0) {
    throw Error(path.string() + ": cannot write in the folder " + folder.string() + " (" + std::error_code(errno, std::generic_category()).message() +
                ")");
  }
}

void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(const std::filesystem::path& temporary)>& write) {
  require_writable_folder(path);
  const std::filesystem::path temporary = temporary_name(path);
  try {
    write(temporary);
  } catch (const Error& error) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    // The writers name the file they were given, the temporary: the user knows only `path`.
    std::string message = error.what();
    const std::string temporary_text = temporary.string();
    if (message.find(temporary_text) == std::string::npos) throw;
    for (std::size_t at = message.find(temporary_text); at != std::string::npos; at = message.find(temporary_text, at)) {
      message.replace(at, temporary_text.size(), path.string());
      at += path.string().size();
    }
    throw Error(message);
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
