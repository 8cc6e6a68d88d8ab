// The temporaries that writes under way have made, so that remove_unfinished_temporaries (the
// CLI's signal handler) can remove them: write_file_atomically's files, and the OpenFOAM writer's
// temporary polyMesh folder with the files in it.
#pragma once

#include <filesystem>

namespace anatomesh::mesh_io_detail {

// The slot that now names `temporary` (a file, or a folder removed after the files), or -1 when
// none is free; forget_temporary(slot) when the write is over, whatever its outcome.
int remember_temporary(const std::filesystem::path& temporary, bool folder);
void forget_temporary(int slot);

// Remembers a temporary for the scope's lifetime.
class RememberedTemporary {
 public:
  RememberedTemporary(const std::filesystem::path& temporary, bool folder) : slot_(remember_temporary(temporary, folder)) {}
  ~RememberedTemporary() { forget_temporary(slot_); }
  RememberedTemporary(const RememberedTemporary&) = delete;
  RememberedTemporary& operator=(const RememberedTemporary&) = delete;

 private:
  int slot_;
};

}  // namespace anatomesh::mesh_io_detail
