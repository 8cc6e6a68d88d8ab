// Atomic file replacement: write beside the target under a unique temporary name, then rename.
#include "anatomesh/mesh_io/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <iterator>
#include <string>
#include <system_error>

#include "anatomesh/core/error.h"
#include "temporary_registry.h"

namespace anatomesh {
namespace {

// The temporaries being written, for remove_unfinished_temporaries: fixed slots of plain
// characters, since a signal handler may neither allocate nor take a lock. A slot is 0 free,
// 1 being filled or emptied, 2 naming a temporary file that exists or may, 3 a temporary folder.
struct TemporarySlot {
  std::atomic<int> state{0};
  char path[4096];
};
TemporarySlot temporary_slots[32];
constexpr int kFileSlot = 2, kFolderSlot = 3;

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

namespace mesh_io_detail {

int remember_temporary(const std::filesystem::path& temporary, bool folder) {
  const std::string& text = temporary.native();
  if (text.size() >= sizeof(TemporarySlot::path)) return -1;
  for (int slot = 0; slot < static_cast<int>(std::size(temporary_slots)); ++slot) {
    int expected = 0;
    if (!temporary_slots[slot].state.compare_exchange_strong(expected, 1)) continue;
    std::memcpy(temporary_slots[slot].path, text.c_str(), text.size() + 1);
    temporary_slots[slot].state.store(folder ? kFolderSlot : kFileSlot);
    return slot;
  }
  return -1;
}

void forget_temporary(int slot) {
  if (slot < 0) return;
  temporary_slots[slot].state.store(1);
  temporary_slots[slot].state.store(0);
}

}  // namespace mesh_io_detail

void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(const std::filesystem::path& temporary)>& write) {
  require_writable_folder(path);
  const std::filesystem::path temporary = temporary_name(path);
  const mesh_io_detail::RememberedTemporary remembered(temporary, false);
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

void remove_unfinished_temporaries() noexcept {
  // Files first, then the folders they were written in (rmdir removes an empty folder only: a
  // folder renamed into place meanwhile is not at its temporary name any more).
  for (TemporarySlot& slot : temporary_slots) {
    if (slot.state.load() == kFileSlot) ::unlink(slot.path);
  }
  for (TemporarySlot& slot : temporary_slots) {
    if (slot.state.load() == kFolderSlot) ::rmdir(slot.path);
  }
}

}  // namespace anatomesh
