// Slice stacks: PNG/TIFF/raw slices by folder, printf pattern and glob; NRRD and DICOM stacks; and the bad inputs.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdint>
#include <fstream>
#include <string>

#include "anatomesh/image_io/image_io.h"
#include "anatomesh/image_io/slice_stack.h"
#include "test_support.h"

namespace anatomesh {
namespace {

namespace fs = std::filesystem;
using testing::expect_error;
using testing::shared_data;
using testing::TemporaryDirectory;

// 7 x 5 pixels, 4 slices; every voxel a different value below 256.
Image make_stack(std::size_t width = 7, std::size_t height = 5, std::size_t slices = 4) {
  Image image;
  image.size = {width, height, slices};
  image.spacing = {0.5, 0.75, 1.0};
  image.values.resize(image.voxel_count());
  for (std::size_t n = 0; n < image.values.size(); ++n) image.values[n] = static_cast<float>((n * 7) % 251);
  return image;
}

void write_raw(const fs::path& path, const std::vector<std::int16_t>& values, bool big_endian, std::size_t header) {
  std::ofstream stream(path, std::ios::binary);
  for (std::size_t n = 0; n < header; ++n) stream.put('H');
  for (const std::int16_t value : values) {
    const auto bits = static_cast<std::uint16_t>(value);
    const char high = static_cast<char>(bits >> 8), low = static_cast<char>(bits & 0xff);
    if (big_endian) {
      stream.put(high);
      stream.put(low);
    } else {
      stream.put(low);
      stream.put(high);
    }
  }
}

TEST(SliceStack, PngSlicesByPatternFolderAndGlobReadTheSameVolume) {
  const TemporaryDirectory folder;
  const Image written = make_stack();
  write_slice_stack(written, folder / "ct%03d.png", "uint8", 1);
  ASSERT_TRUE(fs::exists(folder / "ct001.png"));
  ASSERT_TRUE(fs::exists(folder / "ct004.png"));

  SliceStackOptions options;
  options.pixel_spacing = std::array<double, 2>{0.5, 0.75};
  options.slice_spacing = 2.5;
  for (const fs::path& path : {folder / "ct%03d.png", folder.path(), folder / "ct*.png"}) {
    const Image read = read_slice_stack(path, options);
    EXPECT_EQ(read.size, written.size) << path;
    EXPECT_EQ(read.values, written.values) << path;
    EXPECT_DOUBLE_EQ(read.spacing.x, 0.5);
    EXPECT_DOUBLE_EQ(read.spacing.y, 0.75);
    EXPECT_DOUBLE_EQ(read.spacing.z, 2.5);
  }
  // A range of the pattern, and of a glob's sorted list.
  options.first_index = 2;
  options.last_index = 3;
  const Image middle = read_slice_stack(folder / "ct%03d.png", options);
  ASSERT_EQ(middle.size[2], 2u);
  EXPECT_EQ(middle.at(3, 2, 0), written.at(3, 2, 1));
  options.first_index = 1;
  options.last_index = 2;
  EXPECT_EQ(read_slice_stack(folder / "*.png", options).at(3, 2, 0), written.at(3, 2, 1));
}

TEST(SliceStack, FolderOrderIsNaturalAndTiffKeepsFloats) {
  const TemporaryDirectory folder;
  Image written = make_stack(6, 6, 11);
  written.values[5] = 0.25f;  // a fraction survives float TIFF
  write_slice_stack(written, folder / "s%d.tif", "float", 1);  // s1 ... s11: s10 sorts after s9
  const Image read = read_slice_stack(folder.path(), {});
  ASSERT_EQ(read.size[2], 11u);
  EXPECT_EQ(read.values, written.values);
  EXPECT_DOUBLE_EQ(read.spacing.z, 1.0);
  const auto files = slice_stack_files(folder.path(), {});
  EXPECT_EQ(files[9].filename(), "s10.tif");
}

TEST(SliceStack, RawSlicesWithHeaderAndEndianness) {
  const TemporaryDirectory folder;
  std::vector<std::int16_t> values;
  for (int k = 0; k < 3; ++k) {
    std::vector<std::int16_t> slice;
    for (int n = 0; n < 12; ++n) slice.push_back(static_cast<std::int16_t>(-1000 + 300 * k + 17 * n));
    write_raw(folder / ("slice" + std::to_string(k) + ".raw"), slice, /*big_endian=*/true, 16);
    values.insert(values.end(), slice.begin(), slice.end());
  }
  SliceStackOptions options;
  options.raw_size = std::array<std::size_t, 2>{4, 3};
  options.raw_pixel_type = "int16";
  options.raw_endianness = RawEndianness::kBig;
  options.raw_header_bytes = 16;
  options.pixel_spacing = std::array<double, 2>{0.8, 0.8};
  options.slice_spacing = 3.0;
  const Image image = read_slice_stack(folder / "slice%d.raw", options);
  ASSERT_EQ(image.size, (std::array<std::size_t, 3>{4, 3, 3}));
  for (std::size_t n = 0; n < values.size(); ++n) EXPECT_EQ(image.values[n], static_cast<float>(values[n]));
  EXPECT_DOUBLE_EQ(image.spacing.z, 3.0);
  // The same bytes read little-endian are different numbers: the option is honoured.
  options.raw_endianness = RawEndianness::kLittle;
  EXPECT_NE(read_slice_stack(folder / "slice%d.raw", options).values, image.values);
}

TEST(SliceStack, NrrdHeaderAndDicomFolderAreReadAsVolumes) {
  const TemporaryDirectory folder;
  Image volume = make_stack(8, 8, 5);
  volume.spacing = {0.7, 0.7, 2.0};
  write_dicom_series(volume, folder / "dicom", "int16");
  const Image dicom = read_slice_stack(folder / "dicom", {});
  EXPECT_EQ(dicom.size, volume.size);
  EXPECT_NEAR(dicom.spacing.z, 2.0, 1e-6);
  EXPECT_EQ(slice_stack_files(folder / "dicom", {}).size(), 1u);

  const fs::path head = shared_data("slices/vtkdata_headsq/quarter.nhdr");
  if (head.empty()) GTEST_SKIP() << "shared data slices/vtkdata_headsq/quarter.nhdr is absent";
  const Image stack = read_slice_stack(head, {});
  EXPECT_EQ(stack.size, (std::array<std::size_t, 3>{64, 64, 93}));
  EXPECT_DOUBLE_EQ(stack.spacing.z, 1.5);
}

TEST(SliceStack, LooksLikeSliceStack) {
  const TemporaryDirectory folder;
  fs::create_directories(folder / "png");
  EXPECT_FALSE(looks_like_slice_stack(folder / "png"));  // empty
  write_slice_stack(make_stack(), folder / "png" / "a%d.png", "uint8");
  EXPECT_TRUE(looks_like_slice_stack(folder / "png"));
  EXPECT_TRUE(looks_like_slice_stack(folder / "x%03d.png"));
  EXPECT_TRUE(looks_like_slice_stack(folder / "*.tif"));
  write_dicom_series(make_stack(), folder / "dicom", "int16");
  EXPECT_FALSE(looks_like_slice_stack(folder / "dicom"));
  EXPECT_FALSE(looks_like_slice_stack(folder / "volume.nii.gz"));
}

// ----- bad inputs -------------------------------------------------------------------------------

TEST(SliceStackErrors, SlicesOfDifferentSizes) {
  const TemporaryDirectory folder;
  write_slice_stack(make_stack(7, 5, 3), folder / "s%d.png", "uint8", 1);
  write_slice_stack(make_stack(7, 6, 1), folder / "s%d.png", "uint8", 4);
  expect_error([&] { read_slice_stack(folder / "s%d.png", {}); }, {"s4.png", "7x6", "s1.png", "7x5", "same size"});
}

// A PNG chunk: length, type, data, and the CRC of type and data, as the PNG standard lays it out.
std::string png_chunk(const std::string& type, const std::string& data) {
  std::string chunk;
  const auto put32 = [&chunk](std::uint32_t value) {
    for (int shift = 24; shift >= 0; shift -= 8) chunk.push_back(static_cast<char>((value >> shift) & 0xff));
  };
  put32(static_cast<std::uint32_t>(data.size()));
  const std::string body = type + data;
  chunk += body;
  put32(static_cast<std::uint32_t>(crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size()))));
  return chunk;
}

// A 4 x 4 palette PNG (colour type 3) whose pixel indices are `index(x, y)`, with a palette of
// black, green and blue: a label map as painting programs save it.
std::string palette_png(int (*index)(int, int)) {
  std::string header("\0\0\0\4\0\0\0\4\x08\x03\0\0\0", 13);
  std::string rows;
  for (int y = 0; y < 4; ++y) {
    rows.push_back('\0');  // filter: none
    for (int x = 0; x < 4; ++x) rows.push_back(static_cast<char>(index(x, y)));
  }
  uLongf packed_size = compressBound(static_cast<uLong>(rows.size()));
  std::string packed(packed_size, '\0');
  compress(reinterpret_cast<Bytef*>(packed.data()), &packed_size, reinterpret_cast<const Bytef*>(rows.data()), static_cast<uLong>(rows.size()));
  packed.resize(packed_size);
  return std::string("\x89PNG\r\n\x1a\n", 8) + png_chunk("IHDR", header) + png_chunk("PLTE", std::string("\0\0\0\0\xff\0\0\0\xff", 9)) +
         png_chunk("IDAT", packed) + png_chunk("IEND", "");
}

// Palette slices are read as their indices: expanded to RGB they came out as luminance (the
// labels 1 and 2 as 182.4 and 18.4), and the default "every label but 0" found neither.
TEST(SliceStack, PalettePngSlicesKeepTheirIndices) {
  const TemporaryDirectory folder;
  for (int slice = 0; slice < 3; ++slice) {
    testing::write_text_file(folder / ("p" + std::to_string(slice) + ".png"), palette_png([](int x, int y) { return (x + y) % 3; }));
  }
  const Image image = read_slice_stack(folder / "p%d.png", {});
  EXPECT_EQ(image.at(0, 0, 0), 0.0f);
  EXPECT_EQ(image.at(1, 0, 1), 1.0f);
  EXPECT_EQ(image.at(1, 1, 2), 2.0f);
}

// libpng aborted the process on a PNG cut inside its chunks (SIGABRT, the whole batch gone).
TEST(SliceStackErrors, CutOrCorruptPngIsAnError) {
  const TemporaryDirectory folder;
  const std::string whole = palette_png([](int x, int y) { return (x * y) % 3; });
  for (int slice = 0; slice < 3; ++slice) testing::write_text_file(folder / ("c" + std::to_string(slice) + ".png"), whole);
  testing::write_text_file(folder / "c1.png", whole.substr(0, 30));
  expect_error([&] { read_slice_stack(folder / "c%d.png", {}); }, {"c1.png", "cut short"});
  std::string flipped = whole;
  flipped[45] = static_cast<char>(flipped[45] ^ 0x10);  // inside the PLTE or IDAT data
  testing::write_text_file(folder / "c1.png", flipped);
  expect_error([&] { read_slice_stack(folder / "c%d.png", {}); }, {"c1.png", "checksum"});
  testing::write_text_file(folder / "c1.png", std::string("\x89PNG\r\n\x1a\nxxxx", 12));
  expect_error([&] { read_slice_stack(folder / "c%d.png", {}); }, {"c1.png"});
  expect_error([&] { read_image(folder / "c1.png"); }, {"c1.png"});
}

TEST(SliceStackErrors, MissingSliceInPattern) {
  const TemporaryDirectory folder;
  write_slice_stack(make_stack(7, 5, 5), folder / "s%02d.png", "uint8", 1);
  fs::remove(folder / "s03.png");
  SliceStackOptions range;
  range.first_index = 1;
  range.last_index = 5;
  expect_error([&] { read_slice_stack(folder / "s%02d.png", range); }, {"s03.png", "slice 3", "1..5", "missing"});
  // Without a range the gap is found too, rather than silently reading slices 1-2 only.
  expect_error([&] { read_slice_stack(folder / "s%02d.png", {}); }, {"s03.png", "missing", "s04.png"});
  expect_error([&] { read_slice_stack(folder / "t%02d.png", {}); }, {"t%02d.png", "matches no file"});
}

TEST(SliceStackErrors, EmptyFolderAndUnmatchedGlob) {
  const TemporaryDirectory folder;
  fs::create_directories(folder / "empty");
  testing::write_text_file(folder / "empty" / "notes.txt", "not a slice");
  expect_error([&] { read_slice_stack(folder / "empty", {}); }, {"empty", "holds no slice files"});
  expect_error([&] { read_slice_stack(folder / "empty" / "*.png", {}); }, {"*.png", "matches no file"});
  expect_error([&] { read_slice_stack(folder / "missing", {}); }, {"missing", "not found"});
}

TEST(SliceStackErrors, RawSizeMismatchSingleSliceAndBadOptions) {
  const TemporaryDirectory folder;
  write_raw(folder / "r0.raw", std::vector<std::int16_t>(12, 5), false, 0);
  write_raw(folder / "r1.raw", std::vector<std::int16_t>(11, 5), false, 0);
  SliceStackOptions options;
  options.raw_size = std::array<std::size_t, 2>{4, 3};
  options.raw_pixel_type = "int16";
  expect_error([&] { read_slice_stack(folder / "r%d.raw", options); }, {"r1.raw", "22 bytes", "4x3", "need 24"});
  fs::remove(folder / "r1.raw");
  expect_error([&] { read_slice_stack(folder / "r%d.raw", options); }, {"at least two slices", "found 1"});
  options.raw_pixel_type = "int12";
  expect_error([&] { read_slice_stack(folder / "r%d.raw", options); }, {"raw_pixel_type", "int12"});
  SliceStackOptions bad_spacing;
  bad_spacing.slice_spacing = 0.0;
  expect_error([&] { read_slice_stack(folder / "r%d.raw", bad_spacing); }, {"slice_spacing", "positive"});
  expect_error([&] { read_slice_stack(folder / "r%s.raw", {}); }, {"r%s.raw", "integer conversions"});
  // A .raw file without raw_size is not an image format.
  testing::write_text_file(folder / "q0.dat", "xx");
  testing::write_text_file(folder / "q1.dat", "xx");
  expect_error([&] { read_slice_stack(folder / "q%d.dat", {}); }, {"q0.dat", "raw_size"});
}

}  // namespace
}  // namespace anatomesh
