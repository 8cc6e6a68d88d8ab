// Tests of read_image / write_image / write_dicom_series: real volumes, geometry round trips, and clean failures.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <fstream>
#include <numbers>
#include <set>
#include <string>

#include "anatomesh/core/error.h"
#include "anatomesh/image_io/image_io.h"
#include "test_support.h"

namespace anatomesh {
namespace {

namespace fs = std::filesystem;
using testing::shared_data;
using testing::TemporaryDirectory;
using testing::write_text_file;

using testing::expect_error;

void expect_near(const Vector3& a, const Vector3& b, double tolerance) {
  EXPECT_NEAR(a.x, b.x, tolerance);
  EXPECT_NEAR(a.y, b.y, tolerance);
  EXPECT_NEAR(a.z, b.z, tolerance);
}

Vector3 index_of(std::size_t i, std::size_t j, std::size_t k) {
  return {static_cast<double>(i), static_cast<double>(j), static_cast<double>(k)};
}

// Rotation about z by 30 degrees times a flip of the k axis: non-identity, det = -1.
std::array<double, 9> rotated_flipped_direction() {
  const double c = std::cos(std::numbers::pi / 6.0);
  const double s = std::sin(std::numbers::pi / 6.0);
  return {c, -s, 0.0,  //
          s, c, 0.0,   //
          0.0, 0.0, -1.0};
}

// A small anisotropic test volume; values are integers 0..49 (fit every pixel type) unless
// `fractional`, and differ from voxel to voxel so a permuted axis would show.
Image make_test_image(const std::array<double, 9>& direction, bool fractional = false) {
  Image image;
  image.size = {7, 6, 5};
  // Values exactly representable in float: NIfTI stores origin and affine as 32-bit floats.
  image.spacing = {0.5, 0.75, 1.25};
  image.origin = {12.5, -7.25, 3.0};
  image.direction = direction;
  image.values.resize(image.voxel_count());
  for (std::size_t k = 0; k < image.size[2]; ++k) {
    for (std::size_t j = 0; j < image.size[1]; ++j) {
      for (std::size_t i = 0; i < image.size[0]; ++i) {
        const float value = static_cast<float>((i + 7 * j + 13 * k) % 50);
        image.values[image.linear_index(i, j, k)] = fractional ? value + 0.25f : value;
      }
    }
  }
  return image;
}

void expect_same_geometry_and_values(const Image& written, const Image& read, double tolerance) {
  ASSERT_EQ(read.size, written.size);
  for (int axis = 0; axis < 3; ++axis) EXPECT_NEAR(read.spacing[axis], written.spacing[axis], tolerance);
  for (std::size_t n = 0; n < 9; ++n) EXPECT_NEAR(read.direction[n], written.direction[n], tolerance) << "entry " << n;
  // Both ends of the voxel grid land on the same physical points.
  const auto& size = written.size;
  expect_near(read.index_to_physical(index_of(0, 0, 0)), written.index_to_physical(index_of(0, 0, 0)), tolerance);
  expect_near(read.index_to_physical(index_of(size[0] - 1, size[1] - 1, size[2] - 1)),
              written.index_to_physical(index_of(size[0] - 1, size[1] - 1, size[2] - 1)), tolerance);
  ASSERT_EQ(read.values.size(), written.values.size());
  for (std::size_t n = 0; n < written.values.size(); ++n) {
    ASSERT_EQ(read.values[n], written.values[n]) << "voxel " << n;
  }
}

std::set<std::string> folder_listing(const fs::path& folder) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) names.insert(entry.path().filename().string());
  return names;
}

// ----- real data -----------------------------------------------------------------------------

TEST(ReadImage, CarotidLegacyVtkTakesTheScalarsNotTheVectors) {
  const fs::path path = shared_data("volumes/vtkdata_carotid.vtk");
  if (path.empty()) GTEST_SKIP() << "shared data volumes/vtkdata_carotid.vtk is absent";
  const Image image = read_image(path);
  EXPECT_EQ(image.size, (std::array<std::size_t, 3>{76, 49, 45}));
  expect_near(image.spacing, {1.0, 1.0, 1.0}, 1e-12);
  expect_near(image.origin, {100.0, 80.0, 1.0}, 1e-12);
  const auto [low, high] = std::minmax_element(image.values.begin(), image.values.end());
  // The scalars span 0..580; the velocity vectors would be about -22..17.
  EXPECT_FLOAT_EQ(*low, 0.0f);
  EXPECT_FLOAT_EQ(*high, 580.0f);
}

TEST(ReadImage, FrogTissueMetaImageLabels) {
  const fs::path path = shared_data("volumes/vtkdata_frog/frogtissue.mhd");
  if (path.empty()) GTEST_SKIP() << "shared data volumes/vtkdata_frog/frogtissue.mhd is absent";
  const Image image = read_image(path);
  EXPECT_EQ(image.size, (std::array<std::size_t, 3>{500, 470, 136}));
  expect_near(image.spacing, {1.0, 1.0, 1.5}, 1e-12);
  const std::set<float> labels(image.values.begin(), image.values.end());
  EXPECT_EQ(labels.size(), 26u);  // background + 25 tissues
  EXPECT_EQ(*labels.begin(), 0.0f);
  EXPECT_EQ(*labels.rbegin(), 29.0f);
  const auto labelled = std::count_if(image.values.begin(), image.values.end(), [](float v) { return v > 0.0f; });
  // Counted independently by inflating frogtissue.zraw with Python's zlib. The data README's
  // 1,154,287 comes from a reader that, like ITK 5.2's MetaIO, loses the end of the compressed
  // stream (regression: our reads differed from one run to the next).
  EXPECT_EQ(labelled, 1156957);
  // The same file read again gives the same voxels, bit for bit.
  const Image again = read_image(path);
  EXPECT_TRUE(again.values == image.values);
}

TEST(ReadImage, NiftiTemplateKeepsItkLpsGeometry) {
  const fs::path path = shared_data("volumes/vtkdata_avg152T1_RL_nifti.nii.gz");
  if (path.empty()) GTEST_SKIP() << "shared data volumes/vtkdata_avg152T1_RL_nifti.nii.gz is absent";
  const Image image = read_image(path);
  EXPECT_EQ(image.size, (std::array<std::size_t, 3>{91, 109, 91}));
  expect_near(image.spacing, {2.0, 2.0, 2.0}, 1e-9);
  // Convention: anatomesh keeps ITK's LPS physical space. The file's RAS affine is
  // diag(2,2,2) with origin (-90,-126,-72); ITK negates the first two physical axes, so in LPS
  // the direction is diag(-1,-1,1) and the origin (90,126,-72).
  expect_near(image.origin, {90.0, 126.0, -72.0}, 1e-4);
  const std::array<double, 9> lps{-1, 0, 0, 0, -1, 0, 0, 0, 1};
  for (std::size_t n = 0; n < 9; ++n) EXPECT_NEAR(image.direction[n], lps[n], 1e-6) << "entry " << n;
  // The MNI origin (anterior commissure) is voxel (45, 63, 36), in RAS and LPS alike.
  expect_near(image.index_to_physical(index_of(45, 63, 36)), {0.0, 0.0, 0.0}, 1e-4);
  const auto [low, high] = std::minmax_element(image.values.begin(), image.values.end());
  EXPECT_EQ(*low, 0.0f);
  EXPECT_EQ(*high, 255.0f);
}

TEST(ReadImage, SliceStackDetachedNrrdHeader) {
  const fs::path path = shared_data("slices/vtkdata_headsq/quarter.nhdr");
  if (path.empty()) GTEST_SKIP() << "shared data slices/vtkdata_headsq/quarter.nhdr is absent";
  const Image image = read_image(path);
  EXPECT_EQ(image.size, (std::array<std::size_t, 3>{64, 64, 93}));
  expect_near(image.spacing, {3.2, 3.2, 1.5}, 1e-12);
  const auto [low, high] = std::minmax_element(image.values.begin(), image.values.end());
  EXPECT_EQ(*low, 0.0f);
  EXPECT_EQ(*high, 3926.0f);
  EXPECT_EQ(std::set<float>(image.values.begin(), image.values.end()).size(), 2987u);
}

// ----- round trips -----------------------------------------------------------------------------

class RoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(RoundTrip, KeepsRotatedFlippedGeometryAndValues) {
  const TemporaryDirectory folder;
  const Image image = make_test_image(rotated_flipped_direction(), /*fractional=*/true);
  const fs::path path = folder / ("volume" + GetParam());
  write_image(image, path, "float");
  expect_same_geometry_and_values(image, read_image(path), 1e-6);
}

TEST_P(RoundTrip, EveryPixelTypeKeepsIntegerValues) {
  const TemporaryDirectory folder;
  Image image = make_test_image(rotated_flipped_direction());
  for (const std::string type : {"uint8", "int16", "uint16", "float"}) {
    Image typed = image;
    // Values only the wider types hold.
    if (type == "int16") typed.values[3] = -1234.0f;
    if (type == "uint16") typed.values[3] = 60000.0f;
    const fs::path path = folder / (type + GetParam());
    write_image(typed, path, type);
    expect_same_geometry_and_values(typed, read_image(path), 1e-6);
  }
}

TEST_P(RoundTrip, LeavesOnlyTheTargetFiles) {
  const TemporaryDirectory folder;
  write_image(make_test_image(rotated_flipped_direction()), folder / ("volume" + GetParam()), "uint8");
  std::set<std::string> expected{"volume" + GetParam()};
  if (GetParam() == ".mhd") expected.insert("volume.zraw");
  EXPECT_EQ(folder_listing(folder.path()), expected);
}

INSTANTIATE_TEST_SUITE_P(Formats, RoundTrip, ::testing::Values(".nii", ".nii.gz", ".mha", ".mhd", ".nrrd"),
                         [](const auto& info) {
                           std::string name = info.param.substr(1);
                           std::replace(name.begin(), name.end(), '.', '_');
                           return name;
                         });

TEST(RoundTripLegacyVtk, IdentityDirectionKeepsGeometryAndValues) {
  const TemporaryDirectory folder;
  for (const std::string type : {"uint8", "int16", "uint16", "float"}) {
    const Image image = make_test_image({1, 0, 0, 0, 1, 0, 0, 0, 1}, type == "float");
    const fs::path path = folder / (type + ".vtk");
    write_image(image, path, type);
    expect_same_geometry_and_values(image, read_image(path), 1e-12);
  }
}

TEST(RoundTripLegacyVtk, RotatedDirectionIsRefusedNotDropped) {
  const TemporaryDirectory folder;
  expect_error([&] { write_image(make_test_image(rotated_flipped_direction()), folder / "volume.vtk"); },
               {"volume.vtk", "direction"});
  EXPECT_TRUE(folder_listing(folder.path()).empty());
}

TEST(WriteImage, OverwritesAnExistingFile) {
  const TemporaryDirectory folder;
  Image image = make_test_image(rotated_flipped_direction());
  write_image(image, folder / "volume.nrrd", "uint8");
  image.values[0] = 42.0f;
  write_image(image, folder / "volume.nrrd", "uint8");
  EXPECT_EQ(read_image(folder / "volume.nrrd").values[0], 42.0f);
}

// ----- DICOM ------------------------------------------------------------------------------

TEST(DicomSeries, RoundTripKeepsRotatedGeometry) {
  const TemporaryDirectory folder;
  std::array<double, 9> direction = rotated_flipped_direction();
  direction[8] = 1.0;  // rotation only: a right-handed slice stack
  Image image = make_test_image(direction);
  image.values[5] = -300.0f;
  const fs::path series = folder / "series";
  write_dicom_series(image, series, "int16");
  EXPECT_EQ(folder_listing(series).size(), image.size[2]);
  expect_same_geometry_and_values(image, read_image(series), 1e-6);
}

TEST(DicomSeries, FlippedSliceOrderReadsBackReversedAtTheSamePlaces) {
  const TemporaryDirectory folder;
  const Image image = make_test_image(rotated_flipped_direction());
  write_dicom_series(image, folder / "series", "uint8");
  const Image read = read_image(folder / "series");
  ASSERT_EQ(read.size, image.size);
  const std::size_t last = image.size[2] - 1;
  for (std::size_t k = 0; k < image.size[2]; ++k) {
    for (std::size_t j = 0; j < image.size[1]; ++j) {
      for (std::size_t i = 0; i < image.size[0]; ++i) {
        ASSERT_EQ(read.at(i, j, k), image.at(i, j, last - k));
      }
    }
  }
  expect_near(read.index_to_physical(index_of(0, 0, 0)), image.index_to_physical(index_of(0, 0, last)), 1e-6);
  expect_near(read.index_to_physical(index_of(6, 5, last)), image.index_to_physical(index_of(6, 5, 0)), 1e-6);
  EXPECT_NEAR(read.direction[8], -image.direction[8], 1e-9);
}

TEST(DicomSeries, RefusesFloatAndNonEmptyFolders) {
  const TemporaryDirectory folder;
  const Image image = make_test_image(rotated_flipped_direction());
  expect_error([&] { write_dicom_series(image, folder / "series", "float"); }, {"series", "integers"});
  fs::create_directory(folder / "occupied");
  write_text_file(folder / "occupied" / "note.txt", "x");
  expect_error([&] { write_dicom_series(image, folder / "occupied"); }, {"occupied", "not an empty folder"});
}

// ----- failures -----------------------------------------------------------------------------

TEST(ReadImageErrors, MissingFileIsNamed) {
  expect_error([] { read_image("/nonexistent/brain.nii.gz"); }, {"/nonexistent/brain.nii.gz", "not found"});
}

TEST(ReadImageErrors, GarbageFilesAreNamedWithTheSupportedFormats) {
  const TemporaryDirectory folder;
  for (const std::string name : {"garbage.nii", "garbage.nii.gz", "garbage.mha", "garbage.nrrd", "garbage.xyz"}) {
    write_text_file(folder / name, "this is not an image\n");
    expect_error([&] { read_image(folder / name); }, {name});
  }
  expect_error([&] { read_image(folder / "garbage.xyz"); }, {"supported", "NIfTI", "DICOM"});
  write_text_file(folder / "garbage.vtk", "this is not an image\n");
  expect_error([&] { read_image(folder / "garbage.vtk"); }, {"garbage.vtk", "legacy VTK"});
}

TEST(ReadImageErrors, EmptyFolderHasNoDicomSeries) {
  const TemporaryDirectory folder;
  expect_error([&] { read_image(folder.path()); }, {folder.path().string(), "no DICOM series"});
}

TEST(ReadImageErrors, TruncatedDataIsNamed) {
  const TemporaryDirectory folder;
  write_text_file(folder / "short.mhd",
                  "ObjectType = Image\nNDims = 3\nDimSize = 10 10 10\nElementType = MET_UCHAR\n"
                  "ElementDataFile = short.raw\n");
  write_text_file(folder / "short.raw", std::string(99, 'x'));
  expect_error([&] { read_image(folder / "short.mhd"); }, {"short.mhd"});
}

// ITK's NIfTI reader filled the voxels of a file cut short with zeros: the surface of the
// phantom came out closed, with a flat face where the data ended. Cut plain or compressed, the
// file is now refused with the byte counts.
TEST(ReadImageErrors, TruncatedNiftiIsRefused) {
  const TemporaryDirectory folder;
  const Image image = make_test_image(rotated_flipped_direction(), /*fractional=*/true);
  write_image(image, folder / "whole.nii");
  const std::string bytes = testing::read_text_file(folder / "whole.nii");
  write_text_file(folder / "cut.nii", bytes.substr(0, bytes.size() - 7));
  expect_error([&] { read_image(folder / "cut.nii"); }, {"cut.nii", "shorter than its header says"});
  // The same cut, compressed whole: the stream is sound, the data inside it short.
  write_image(image, folder / "whole.nii.gz");
  EXPECT_EQ(read_image(folder / "whole.nii.gz").values, read_image(folder / "whole.nii").values);
  const std::string compressed = testing::read_text_file(folder / "whole.nii.gz");
  write_text_file(folder / "cut.nii.gz", compressed.substr(0, compressed.size() / 2));
  expect_error([&] { read_image(folder / "cut.nii.gz"); }, {"cut.nii.gz"});
}

// A NIfTI-1 file written byte by byte: 4 x 3 x 2 int16 voxels (value i + 4 j + 12 k), voxel size
// 0.5 x 1 x 2 mm, no qform or sform unless the caller sets them in the returned header.
struct HandNifti {
  std::string header = std::string(352, '\0');
  template <class Value>
  void put(std::size_t offset, Value value) { std::memcpy(header.data() + offset, &value, sizeof(Value)); }
  HandNifti() {
    put<std::int32_t>(0, 348);
    const std::int16_t dim[8] = {3, 4, 3, 2, 1, 1, 1, 1};
    for (int i = 0; i < 8; ++i) put<std::int16_t>(40 + 2 * i, dim[i]);
    put<std::int16_t>(70, 4);   // NIFTI_TYPE_INT16
    put<std::int16_t>(72, 16);  // bitpix
    const float pixdim[8] = {1.0f, 0.5f, 1.0f, 2.0f, 1.0f, 1.0f, 1.0f, 1.0f};
    for (int i = 0; i < 8; ++i) put<float>(76 + 4 * i, pixdim[i]);
    put<float>(108, 352.0f);  // vox_offset
    std::memcpy(header.data() + 344, "n+1", 4);
  }
  void write(const fs::path& path) const {
    std::string bytes = header;
    for (std::int16_t value = 0; value < 24; ++value) bytes.append(reinterpret_cast<const char*>(&value), 2);
    write_text_file(path, bytes);
  }
};

// Integer voxels with an intensity scaling (the usual CT layout, scl_inter = -1024) were refused as
// cut short: the length check counted ITK's rescaled floats, not the file's int16. They are read,
// scaled.
TEST(ReadImage, ScaledIntegerNiftiIsReadScaled) {
  const TemporaryDirectory folder;
  HandNifti nifti;
  nifti.put<float>(112, 2.0f);      // scl_slope
  nifti.put<float>(116, -1024.0f);  // scl_inter
  nifti.write(folder / "ct.nii");
  const Image image = read_image(folder / "ct.nii");
  ASSERT_EQ(image.voxel_count(), 24u);
  EXPECT_FLOAT_EQ(image.values[image.linear_index(3, 2, 1)], 2.0f * 23.0f - 1024.0f);
  EXPECT_FLOAT_EQ(image.values[0], -1024.0f);
  EXPECT_DOUBLE_EQ(image.spacing[0], 0.5);
  EXPECT_DOUBLE_EQ(image.spacing[2], 2.0);
}

// A NaN in the sform aborted the process inside ITK (exit 134, no message; a batch died with it),
// and a voxel size of 0 was read as 1 mm. Both are refused, naming the field.
TEST(ReadImageErrors, NiftiGeometryThatIsNotANumberIsRefused) {
  const TemporaryDirectory folder;
  {
    HandNifti nifti;
    nifti.put<std::int16_t>(254, 2);  // sform_code
    const float srow[12] = {std::numeric_limits<float>::quiet_NaN(), 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
    for (int i = 0; i < 12; ++i) nifti.put<float>(280 + 4 * i, srow[i]);
    nifti.write(folder / "nan_sform.nii");
    expect_error([&] { read_image(folder / "nan_sform.nii"); }, {"nan_sform.nii", "sform", "srow_x[0]", "finite"});
  }
  {
    HandNifti nifti;
    nifti.put<std::int16_t>(252, 1);  // qform_code
    nifti.put<float>(272, std::numeric_limits<float>::infinity());  // qoffset_y
    nifti.write(folder / "inf_qform.nii");
    expect_error([&] { read_image(folder / "inf_qform.nii"); }, {"inf_qform.nii", "qoffset_y"});
  }
  {
    HandNifti nifti;
    nifti.put<float>(80, 0.0f);  // pixdim[1]
    nifti.write(folder / "zero_size.nii");
    expect_error([&] { read_image(folder / "zero_size.nii"); }, {"zero_size.nii", "pixdim[1]", "0"});
  }
  {
    // A NIfTI-2 header (its first field 540): ITK 5.2 reads none, and said the format was unknown.
    HandNifti nifti;
    nifti.header.resize(544, '\0');
    nifti.put<std::int32_t>(0, 540);
    nifti.write(folder / "version2.nii");
    expect_error([&] { read_image(folder / "version2.nii"); }, {"version2.nii", "NIfTI-2", "NIfTI-1"});
  }
  HandNifti sound;
  sound.write(folder / "sound.nii");
  EXPECT_EQ(read_image(folder / "sound.nii").voxel_count(), 24u);
}

TEST(ReadImageErrors, MissingMetaDataFileIsNamed) {
  const TemporaryDirectory folder;
  write_text_file(folder / "header.mhd",
                  "ObjectType = Image\nNDims = 3\nDimSize = 4 4 4\nElementType = MET_UCHAR\nElementDataFile = nothere.raw\n");
  expect_error([&] { read_image(folder / "header.mhd"); }, {"header.mhd", "nothere.raw", "does not exist"});
}

TEST(ReadImageErrors, TwoDimensionalImage) {
  const TemporaryDirectory folder;
  write_text_file(folder / "slice.mha",
                  "ObjectType = Image\nNDims = 2\nDimSize = 4 3\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n" +
                      std::string(12, '\1'));
  expect_error([&] { read_image(folder / "slice.mha"); }, {"slice.mha", "2D image", "4x3"});
  // One voxel thick counts as 2D too.
  Image thin = make_test_image({1, 0, 0, 0, 1, 0, 0, 0, 1});
  thin.size[2] = 1;
  thin.values.resize(thin.voxel_count());
  write_image(thin, folder / "thin.nrrd");
  expect_error([&] { read_image(folder / "thin.nrrd"); }, {"thin.nrrd", "2D image", "7x6x1"});
}

TEST(ReadImageErrors, EmptyImage) {
  const TemporaryDirectory folder;
  write_text_file(folder / "empty.vtk",
                  "# vtk DataFile Version 3.0\nempty\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 0 4 4\n"
                  "SPACING 1 1 1\nORIGIN 0 0 0\nPOINT_DATA 0\nSCALARS s float\nLOOKUP_TABLE default\n");
  expect_error([&] { read_image(folder / "empty.vtk"); }, {"empty.vtk", "empty image", "0x4x4"});
  write_text_file(folder / "empty.mha",
                  "ObjectType = Image\nNDims = 3\nDimSize = 4 0 3\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n");
  expect_error([&] { read_image(folder / "empty.mha"); }, {"empty.mha", "empty image", "4x0x3"});
}

TEST(ReadImageErrors, MultiComponentImageGivesTheCount) {
  const TemporaryDirectory folder;
  write_text_file(folder / "rgb.mha",
                  "ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\nElementNumberOfChannels = 3\n"
                  "ElementType = MET_UCHAR\nElementDataFile = LOCAL\n" +
                      std::string(24, '\1'));
  expect_error([&] { read_image(folder / "rgb.mha"); }, {"rgb.mha", "3 components"});
}

TEST(ReadImageErrors, FourDimensionalImage) {
  const TemporaryDirectory folder;
  write_text_file(folder / "series.mha",
                  "ObjectType = Image\nNDims = 4\nDimSize = 2 2 2 3\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n" +
                      std::string(24, '\1'));
  expect_error([&] { read_image(folder / "series.mha"); }, {"series.mha", "4D image"});
}

// ----- legacy VTK details -------------------------------------------------------------------------

const char* kVtkHeader =
    "# vtk DataFile Version 3.0\nhand made\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\n"
    "SPACING 1 2 3\nORIGIN -1 -2 -3\nPOINT_DATA 8\n";

TEST(LegacyVtk, VectorsBeforeScalarsAreSkipped) {
  const TemporaryDirectory folder;
  write_text_file(folder / "flow.vtk", std::string(kVtkHeader) + "VECTORS velocity float\n" +
                                           "1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24\n"
                                           "SCALARS speed short\nLOOKUP_TABLE default\n0 10 20 30 40 50 60 70\n");
  const Image image = read_image(folder / "flow.vtk");
  expect_near(image.spacing, {1, 2, 3}, 0.0);
  expect_near(image.origin, {-1, -2, -3}, 0.0);
  EXPECT_EQ(image.values, (std::vector<float>{0, 10, 20, 30, 40, 50, 60, 70}));
}

TEST(LegacyVtk, VectorsOnlyOrMultiComponentScalarsAreRefused) {
  const TemporaryDirectory folder;
  std::string vectors = std::string(kVtkHeader) + "VECTORS velocity float\n";
  for (int n = 0; n < 24; ++n) vectors += "1 ";
  write_text_file(folder / "vectors.vtk", vectors + "\n");
  expect_error([&] { read_image(folder / "vectors.vtk"); }, {"vectors.vtk", "no SCALARS"});
  std::string colours = std::string(kVtkHeader) + "SCALARS colour float 3\nLOOKUP_TABLE default\n";
  for (int n = 0; n < 24; ++n) colours += "0.5 ";
  write_text_file(folder / "rgb.vtk", colours + "\n");
  expect_error([&] { read_image(folder / "rgb.vtk"); }, {"rgb.vtk", "3 components"});
}

// ----- NRRD with space + spacings (the slice-stack style), built by hand --------------------------

TEST(NrrdRepair, DetachedFileListAndAttachedData) {
  const TemporaryDirectory folder;
  // Two 2x2 slices of uint8, listed one file each.
  write_text_file(folder / "a.raw", std::string("\x01\x02\x03\x04", 4));
  write_text_file(folder / "b.raw", std::string("\x05\x06\x07\x08", 4));
  write_text_file(folder / "list.nhdr",
                  "NRRD0004\ndimension: 3\nsizes: 2 2 2\nspacings: 0.5 0.25 2\ntype: uchar\nencoding: raw\n"
                  "space: left-posterior-superior\ndata file: LIST\na.raw\nb.raw\n");
  const Image listed = read_image(folder / "list.nhdr");
  expect_near(listed.spacing, {0.5, 0.25, 2.0}, 1e-12);
  EXPECT_EQ(listed.values, (std::vector<float>{1, 2, 3, 4, 5, 6, 7, 8}));
  write_text_file(folder / "attached.nrrd",
                  "NRRD0004\ndimension: 3\nsizes: 2 2 2\nspacings: 1 1 3\ntype: uchar\nencoding: raw\n"
                  "space: 3D-left-handed\n\n" +
                      std::string("\x08\x07\x06\x05\x04\x03\x02\x01", 8));
  const Image attached = read_image(folder / "attached.nrrd");
  expect_near(attached.spacing, {1.0, 1.0, 3.0}, 1e-12);
  EXPECT_EQ(attached.values, (std::vector<float>{8, 7, 6, 5, 4, 3, 2, 1}));
}

// ----- write failures -------------------------------------------------------------------------

TEST(WriteImageErrors, ChoicesAreListed) {
  const TemporaryDirectory folder;
  const Image image = make_test_image(rotated_flipped_direction());
  expect_error([&] { write_image(image, folder / "volume.png"); }, {"volume.png", ".nii.gz", ".nrrd"});
  expect_error([&] { write_image(image, folder / "volume.nrrd", "int64"); }, {"volume.nrrd", "int64", "uint16"});
  expect_error([&] { write_image(image, folder / "missing" / "volume.nrrd"); }, {"volume.nrrd", "does not exist"});
  Image bright = image;
  bright.values[image.linear_index(1, 2, 3)] = 300.0f;
  expect_error([&] { write_image(bright, folder / "bright.nrrd", "uint8"); }, {"bright.nrrd", "1 2 3", "300"});
  EXPECT_TRUE(folder_listing(folder.path()).empty());
}

}  // namespace
}  // namespace anatomesh
