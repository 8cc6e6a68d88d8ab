// Our own inflation of zlib-compressed MetaImage data (.mhd + .zraw, or .mha with LOCAL data).
// ITK 5.2's bundled MetaIO can leave the end of the buffer uninflated while reporting success
// (MET_PerformUncompression; fixed upstream after 5.2), so the voxels of a compressed file came
// back different from one read to the next. Geometry still comes from ITK; the voxels from here.
#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "anatomesh/core/error.h"
#include "image_io_internal.h"

namespace anatomesh::image_io_detail {
namespace {

std::string trim(std::string text) {
  const auto first = text.find_first_not_of(" \t\r");
  const auto last = text.find_last_not_of(" \t\r");
  return first == std::string::npos ? std::string() : text.substr(first, last - first + 1);
}

template <class T>
void convert(const std::vector<unsigned char>& bytes, bool swap, std::vector<float>& out) {
  const std::size_t count = bytes.size() / sizeof(T);
  out.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, &bytes[i * sizeof(T)], sizeof(T));
    if (swap) {
      for (std::size_t b = 0; b < sizeof(T) / 2; ++b) std::swap(raw[b], raw[sizeof(T) - 1 - b]);
    }
    T value;
    std::memcpy(&value, raw, sizeof(T));
    out[i] = static_cast<float>(value);
  }
}

}  // namespace

std::optional<std::vector<float>> read_compressed_meta_voxels(const std::filesystem::path& header_path, std::size_t voxel_count) {
  std::ifstream stream(header_path, std::ios::binary);
  if (!stream) return std::nullopt;
  std::string line;
  bool compressed = false, msb = false;
  std::string element_type, data_file;
  std::streamoff local_offset = -1;
  while (std::getline(stream, line)) {
    const auto equals = line.find('=');
    if (equals == std::string::npos) continue;
    const std::string key = trim(line.substr(0, equals));
    const std::string value = trim(line.substr(equals + 1));
    if (key == "CompressedData") compressed = value == "True" || value == "true" || value == "1";
    if (key == "BinaryDataByteOrderMSB" || key == "ElementByteOrderMSB") msb = value == "True" || value == "true" || value == "1";
    if (key == "ElementType") element_type = value;
    if (key == "ElementNumberOfChannels" && value != "1") return std::nullopt;  // ITK's checks reject these
    if (key == "ElementDataFile") {  // always the last header line
      data_file = value;
      if (value == "LOCAL") local_offset = stream.tellg();
      break;
    }
  }
  if (!compressed || data_file.empty() || data_file == "LIST" || data_file.find('%') != std::string::npos) return std::nullopt;

  std::vector<unsigned char> packed;
  const std::filesystem::path data_path = local_offset >= 0 ? header_path : header_path.parent_path() / data_file;
  std::ifstream data(data_path, std::ios::binary);
  if (!data) throw Error(header_path.string() + ": cannot open its data file " + data_path.string());
  if (local_offset >= 0) data.seekg(local_offset);
  packed.assign(std::istreambuf_iterator<char>(data), std::istreambuf_iterator<char>());

  std::size_t element_size = 0;
  if (element_type == "MET_UCHAR" || element_type == "MET_CHAR") element_size = 1;
  else if (element_type == "MET_USHORT" || element_type == "MET_SHORT") element_size = 2;
  else if (element_type == "MET_UINT" || element_type == "MET_INT" || element_type == "MET_FLOAT") element_size = 4;
  else if (element_type == "MET_DOUBLE") element_size = 8;
  else return std::nullopt;  // leave unusual types to ITK

  std::vector<unsigned char> bytes(voxel_count * element_size);
  z_stream inflater{};
  // 15 + 32: accept zlib or gzip headers, as MetaIO writes either.
  if (inflateInit2(&inflater, 15 + 32) != Z_OK) throw Error(header_path.string() + ": cannot start zlib");
  inflater.next_in = packed.data();
  inflater.avail_in = static_cast<uInt>(packed.size());
  inflater.next_out = bytes.data();
  inflater.avail_out = static_cast<uInt>(bytes.size());
  const int status = inflate(&inflater, Z_FINISH);
  const std::size_t produced = bytes.size() - inflater.avail_out;
  inflateEnd(&inflater);
  if ((status != Z_STREAM_END && status != Z_OK && status != Z_BUF_ERROR) || produced != bytes.size()) {
    throw Error(header_path.string() + ": compressed data in " + data_path.string() + " inflates to " + std::to_string(produced) +
                " bytes, the header needs " + std::to_string(bytes.size()));
  }
  const bool swap = msb;  // every machine this runs on is little-endian
  std::vector<float> values;
  if (element_type == "MET_UCHAR") convert<std::uint8_t>(bytes, false, values);
  else if (element_type == "MET_CHAR") convert<std::int8_t>(bytes, false, values);
  else if (element_type == "MET_USHORT") convert<std::uint16_t>(bytes, swap, values);
  else if (element_type == "MET_SHORT") convert<std::int16_t>(bytes, swap, values);
  else if (element_type == "MET_UINT") convert<std::uint32_t>(bytes, swap, values);
  else if (element_type == "MET_INT") convert<std::int32_t>(bytes, swap, values);
  else if (element_type == "MET_FLOAT") convert<float>(bytes, swap, values);
  else convert<double>(bytes, swap, values);
  return values;
}

}  // namespace anatomesh::image_io_detail
