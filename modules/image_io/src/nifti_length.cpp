// The length check of a NIfTI file's voxel data, which ITK's NIfTI reader does not make: a file
// cut short read as a full image with the missing voxels zero (the helper's sphere phantom cut
// after 600 of its 1000 voxel bytes gave a closed surface with a flat face where the data ended).
#include <zlib.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <string>

#include "image_io_internal.h"

namespace anatomesh::image_io_detail {
namespace {

std::uint32_t swap32(std::uint32_t value) {
  return (value >> 24) | ((value >> 8) & 0xff00u) | ((value << 8) & 0xff0000u) | (value << 24);
}

// gzopen reads a plain file as it is, so one path serves .nii and .nii.gz.
class GzipFile {
 public:
  explicit GzipFile(const std::filesystem::path& path) : file_(gzopen(path.string().c_str(), "rb")) {}
  ~GzipFile() {
    if (file_ != nullptr) gzclose(file_);
  }
  GzipFile(const GzipFile&) = delete;
  GzipFile& operator=(const GzipFile&) = delete;
  gzFile get() const { return file_; }

 private:
  gzFile file_;
};

}  // namespace

void check_nifti_data_length(const std::filesystem::path& path, std::uint64_t data_bytes, const std::string& name) {
  const GzipFile file(path);
  if (file.get() == nullptr) throw Error(name + ": cannot open the file");
  std::array<unsigned char, 540> header{};
  const int header_read = gzread(file.get(), header.data(), static_cast<unsigned>(header.size()));
  if (header_read < 348) throw Error(name + ": the NIfTI header is cut short (" + std::to_string(std::max(header_read, 0)) + " bytes)");
  std::uint32_t header_size = 0;
  std::memcpy(&header_size, header.data(), 4);
  const bool swapped = header_size != 348 && header_size != 540;
  if (swapped) header_size = swap32(header_size);
  std::uint64_t data_offset = 0;
  if (header_size == 348) {
    // NIfTI-1: vox_offset, a float at byte 108.
    std::uint32_t bits = 0;
    std::memcpy(&bits, header.data() + 108, 4);
    if (swapped) bits = swap32(bits);
    float offset = 0.0f;
    std::memcpy(&offset, &bits, 4);
    data_offset = offset >= 352.0f ? static_cast<std::uint64_t>(offset) : 352;
  } else if (header_size == 540 && header_read >= 540) {
    // NIfTI-2: vox_offset, an int64 at byte 168.
    std::uint64_t offset = 0;
    std::memcpy(&offset, header.data() + 168, 8);
    if (swapped) offset = (static_cast<std::uint64_t>(swap32(static_cast<std::uint32_t>(offset))) << 32) | swap32(static_cast<std::uint32_t>(offset >> 32));
    data_offset = offset;
  } else {
    return;  // not a single-file NIfTI header this check knows (ITK has read it already)
  }
  // Count what follows the header, a megabyte at a time.
  std::uint64_t total = static_cast<std::uint64_t>(header_read);
  std::string buffer(1 << 20, '\0');
  while (true) {
    const int read = gzread(file.get(), buffer.data(), static_cast<unsigned>(buffer.size()));
    if (read < 0) {
      int code = 0;
      throw Error(name + ": the compressed data is corrupt (" + gzerror(file.get(), &code) + ")");
    }
    if (read == 0) break;
    total += static_cast<std::uint64_t>(read);
    if (total >= data_offset + data_bytes) break;
  }
  int code = 0;
  const char* message = gzerror(file.get(), &code);
  if (code != Z_OK && code != Z_STREAM_END) throw Error(name + ": the compressed data is corrupt (" + message + ")");
  if (total < data_offset + data_bytes) {
    throw Error(name + ": the image data is shorter than its header says (" + std::to_string(total > data_offset ? total - data_offset : 0) +
                " of " + std::to_string(data_bytes) + " bytes after the header's offset " + std::to_string(data_offset) + ")");
  }
}

}  // namespace anatomesh::image_io_detail
