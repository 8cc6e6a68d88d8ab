// A structural check of a PNG file before libpng sees it: on a file cut inside its chunks, or with
// garbage after the signature, ITK's PNG reader let libpng abort the process ("libpng error:
// Read Error", SIGABRT), which took a whole batch down with it. Each chunk's length must fit in
// the file and its CRC must match; IHDR must come first, and IDAT and IEND must be there.
#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>

#include "image_io_internal.h"

namespace anatomesh::image_io_detail {
namespace {

std::uint32_t big_endian_32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]};
}

}  // namespace

void check_png_structure(const std::filesystem::path& path, const std::string& name) {
  std::ifstream stream(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(stream)), std::istreambuf_iterator<char>());
  if (!stream && !stream.eof()) throw Error(name + ": cannot read the file");
  static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  if (bytes.size() < 8 || !std::equal(kSignature, kSignature + 8, data)) throw Error(name + ": not a PNG file (no PNG signature)");
  std::size_t at = 8;
  bool header = false, image_data = false, end = false;
  while (at < bytes.size() && !end) {
    if (bytes.size() - at < 12) throw Error(name + ": the PNG is cut short (a chunk header at byte " + std::to_string(at) + ")");
    const std::uint32_t length = big_endian_32(data + at);
    const std::string type(bytes, at + 4, 4);
    if (length > bytes.size() - at - 12) {
      throw Error(name + ": the PNG is cut short (its " + type + " chunk at byte " + std::to_string(at) + " claims " +
                  std::to_string(length) + " bytes)");
    }
    const auto crc = static_cast<std::uint32_t>(crc32(crc32(0L, Z_NULL, 0), data + at + 4, static_cast<uInt>(length + 4)));
    if (crc != big_endian_32(data + at + 8 + length)) {
      throw Error(name + ": the PNG is corrupt (the " + type + " chunk at byte " + std::to_string(at) + " fails its checksum)");
    }
    if (!header && type != "IHDR") throw Error(name + ": the PNG does not start with its IHDR chunk");
    header = true;
    image_data = image_data || type == "IDAT";
    end = type == "IEND";
    at += 12 + length;
  }
  if (!image_data || !end) throw Error(name + ": the PNG is cut short (" + (image_data ? "no IEND chunk" : "no image data") + ")");
}

}  // namespace anatomesh::image_io_detail
