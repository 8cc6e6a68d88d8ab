// The checks of a NIfTI file that ITK's NIfTI reader does not make, before ITK reads it: the
// length of its voxel data (a file cut short read as a full image with the missing voxels zero:
// the helper's sphere phantom cut after 600 of its 1000 voxel bytes gave a closed surface with a
// flat face where the data ended), and the numbers of its geometry (a NaN in the sform aborted
// the process inside ITK; a voxel size of 0 was read as 1 mm).
#include <zlib.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cmath>
#include <cstring>
#include <sstream>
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

namespace {

// The header fields this check reads, in host order.
struct NiftiHeader {
  std::uint64_t data_offset = 0;
  std::uint64_t data_bytes = 0;
  int dimensions = 0;
  std::array<double, 8> pixdim{};
  short qform_code = 0, sform_code = 0;
  std::array<double, 6> quaternion{};  // quatern_b, c, d, qoffset_x, y, z
  std::array<double, 12> srow{};
  double slope = 0.0, intercept = 0.0;
};

std::string number_text(double value) {
  std::ostringstream stream;
  stream << value;
  return stream.str();
}

// The voxel bytes the header's own datatype and dimensions ask for (not ITK's, which counts the
// rescaled pixel type when scl_slope is set: a CT file with an intercept of -1024 was refused as
// cut short).
std::uint64_t voxel_bytes(const std::array<std::int64_t, 8>& dim, int bitpix, const std::string& name) {
  if (dim[0] < 1 || dim[0] > 7) throw Error(name + ": the NIfTI header gives " + std::to_string(dim[0]) + " dimensions (1 to 7 allowed)");
  if (bitpix <= 0 || bitpix % 8 != 0) throw Error(name + ": the NIfTI header gives " + std::to_string(bitpix) + " bits per voxel");
  std::uint64_t count = 1;
  for (int i = 1; i <= dim[0]; ++i) {
    if (dim[i] < 1) throw Error(name + ": the NIfTI header gives dimension " + std::to_string(i) + " a size of " + std::to_string(dim[i]));
    const auto size = static_cast<std::uint64_t>(dim[i]);
    if (count > (std::uint64_t{1} << 50) / size) throw Error(name + ": the NIfTI header's dimensions give more voxels than can be read");
    count *= size;
  }
  return count * static_cast<std::uint64_t>(bitpix / 8);
}

}  // namespace

void check_nifti_file(const std::filesystem::path& path, const std::string& name) {
  const GzipFile file(path);
  if (file.get() == nullptr) throw Error(name + ": cannot open the file");
  std::array<unsigned char, 540> header{};
  const int header_read = gzread(file.get(), header.data(), static_cast<unsigned>(header.size()));
  if (header_read < 348) throw Error(name + ": the NIfTI header is cut short (" + std::to_string(std::max(header_read, 0)) + " bytes)");
  std::uint32_t header_size = 0;
  std::memcpy(&header_size, header.data(), 4);
  const bool swapped = header_size != 348 && header_size != 540;
  if (swapped) header_size = swap32(header_size);
  const unsigned char* h = header.data();
  NiftiHeader fields;
  std::array<std::int64_t, 8> dim{};
  if (header_size == 348) {
    // NIfTI-1: dim (8 int16) at 40, bitpix at 72, pixdim (8 float) at 76, vox_offset at 108,
    // scl_slope and scl_inter at 112 and 116, qform_code and sform_code at 252, the quaternion
    // and its offset (6 float) at 256, srow_x, y, z (12 float) at 280.
    for (int i = 0; i < 8; ++i) dim[i] = load_value<std::int16_t>(h + 40 + 2 * i, swapped);
    fields.data_bytes = voxel_bytes(dim, load_value<std::int16_t>(h + 72, swapped), name);
    for (int i = 0; i < 8; ++i) fields.pixdim[i] = load_value<float>(h + 76 + 4 * i, swapped);
    const float offset = load_value<float>(h + 108, swapped);
    fields.data_offset = offset >= 352.0f ? static_cast<std::uint64_t>(offset) : 352;
    fields.slope = load_value<float>(h + 112, swapped);
    fields.intercept = load_value<float>(h + 116, swapped);
    fields.qform_code = load_value<std::int16_t>(h + 252, swapped);
    fields.sform_code = load_value<std::int16_t>(h + 254, swapped);
    for (int i = 0; i < 6; ++i) fields.quaternion[i] = load_value<float>(h + 256 + 4 * i, swapped);
    for (int i = 0; i < 12; ++i) fields.srow[i] = load_value<float>(h + 280 + 4 * i, swapped);
  } else if (header_size == 540) {
    // ITK 5.2's NIfTI reader (Debian's, which this build uses) knows NIfTI-1 only, and answered
    // "not an image format anatomesh can read".
    throw Error(name + ": a NIfTI-2 file, which this build's image reader (ITK 5.2) does not read; save it as NIfTI-1 "
                "(nibabel: nib.save(nib.Nifti1Image(image.get_fdata(), image.affine), 'out.nii.gz'))");
  } else {
    return;  // not a single-file NIfTI header this check knows (ITK reads it, or refuses it)
  }
  fields.dimensions = static_cast<int>(dim[0]);
  // The geometry ITK builds from the header: non-finite numbers there aborted the process inside
  // ITK (a NaN in srow_x), and a voxel size of 0 was silently read as 1 mm.
  const int spatial = std::min(fields.dimensions, 3);
  if (fields.sform_code > 0) {
    for (int i = 0; i < 12; ++i) {
      if (!std::isfinite(fields.srow[i])) {
        throw Error(name + ": the NIfTI header's sform (srow_" + std::string(1, "xyz"[i / 4]) + "[" + std::to_string(i % 4) +
                    "]) is " + number_text(fields.srow[i]) + ", not a finite number");
      }
    }
  }
  if (fields.qform_code > 0) {
    static constexpr const char* kQuaternionNames[6] = {"quatern_b", "quatern_c", "quatern_d", "qoffset_x", "qoffset_y", "qoffset_z"};
    for (int i = 0; i < 6; ++i) {
      if (!std::isfinite(fields.quaternion[i])) {
        throw Error(name + ": the NIfTI header's qform (" + kQuaternionNames[i] + ") is " + number_text(fields.quaternion[i]) +
                    ", not a finite number");
      }
    }
  }
  if (fields.sform_code <= 0) {
    // Without an sform the voxel size is pixdim's (qform and the plain scaling alike).
    for (int i = 1; i <= spatial; ++i) {
      if (!std::isfinite(fields.pixdim[i]) || fields.pixdim[i] == 0.0) {
        throw Error(name + ": the NIfTI header's voxel size pixdim[" + std::to_string(i) + "] is " + number_text(fields.pixdim[i]) +
                    " (a finite, non-zero size in mm is needed)");
      }
    }
  }
  if (fields.slope != 0.0 && (!std::isfinite(fields.slope) || !std::isfinite(fields.intercept))) {
    throw Error(name + ": the NIfTI header's intensity scaling (scl_slope " + number_text(fields.slope) + ", scl_inter " +
                number_text(fields.intercept) + ") is not finite");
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
    if (total >= fields.data_offset + fields.data_bytes) break;
  }
  int code = 0;
  const char* message = gzerror(file.get(), &code);
  if (code != Z_OK && code != Z_STREAM_END) throw Error(name + ": the compressed data is corrupt (" + message + ")");
  if (total < fields.data_offset + fields.data_bytes) {
    throw Error(name + ": the image data is shorter than its header says (" +
                std::to_string(total > fields.data_offset ? total - fields.data_offset : 0) + " of " + std::to_string(fields.data_bytes) +
                " bytes after the header's offset " + std::to_string(fields.data_offset) + ")");
  }
}

}  // namespace anatomesh::image_io_detail
