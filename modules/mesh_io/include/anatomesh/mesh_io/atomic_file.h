// Writes a file under a temporary name beside its target and renames it into place, so a
// failed write never leaves a half-written file or clobbers an existing one.
#pragma once

#include <filesystem>
#include <functional>

namespace anatomesh {

// Calls write(temporary) to produce the file next to `path` under a temporary name (same
// folder, so the final rename cannot cross file systems), then renames it onto `path`.
// If `write` throws, the temporary is removed and the exception propagates unchanged; `path`
// keeps whatever it held before.  Throws Error naming `path` when the rename fails or when
// `write` returned without creating the temporary.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(const std::filesystem::path& temporary)>& write);

}  // namespace anatomesh
