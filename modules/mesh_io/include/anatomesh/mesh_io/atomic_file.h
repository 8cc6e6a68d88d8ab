// Writes a file under a temporary name beside its target and renames it into place, so a
// failed write never leaves a half-written file or clobbers an existing one.
#pragma once

#include <filesystem>
#include <functional>

namespace anatomesh {

// Calls write(temporary) to produce the file next to `path` under a temporary name (same
// folder, so the final rename cannot cross file systems), then renames it onto `path`.
// If `write` throws, the temporary is removed and the exception propagates (an Error with the
// temporary's name in its message put in terms of `path`); `path` keeps whatever it held before.  Throws Error naming `path` when the rename fails or when
// `write` returned without creating the temporary.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(const std::filesystem::path& temporary)>& write);

// Removes the temporaries of the writes under way: write_file_atomically's files and the
// OpenFOAM writer's temporary polyMesh (its files, then the empty folders). Async-signal-safe
// (unlink and rmdir only): for the program's SIGINT / SIGTERM handler, so that a run stopped while
// writing leaves no hidden ".NAME.tmp-..." beside its outputs. The library installs no handler.
void remove_unfinished_temporaries() noexcept;

// Throws Error naming `path` unless its folder exists and this process may create files in it:
// for commands to check every output before their work, not after it.
void require_writable_folder(const std::filesystem::path& path);

}  // namespace anatomesh
