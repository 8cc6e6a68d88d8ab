// DICOM series folders: reading the first series sorted by slice position, and writing a volume as a series, through GDCM.
#include <array>
#include <charconv>
#include <cstdint>
#include <string>
#include <vector>

#include <gdcmTrace.h>
#include <itkGDCMImageIO.h>
#include <itkGDCMSeriesFileNames.h>
#include <itkImage.h>
#include <itkImageSeriesReader.h>
#include <itkImageSeriesWriter.h>
#include <itkMetaDataObject.h>
#include <itkNumericSeriesFileNames.h>

#include "anatomesh/image_io/image_io.h"
#include "image_io_internal.h"
#include "itk_support.h"

namespace anatomesh {
namespace {

namespace fs = std::filesystem;
using namespace image_io_detail;
using FloatImage = itk::Image<float, 3>;

// DICOM decimal strings (VR DS) hold at most 16 characters: 10 significant digits fit any
// coordinate below 10^5 mm with its sign and exponent-free form, and are exact to 1e-5 mm.
std::string decimal_string(double value) {
  std::array<char, 32> buffer{};
  auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  std::string text(buffer.data(), result.ptr);
  if (text.size() > 16) {
    result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value, std::chars_format::general, 10);
    text.assign(buffer.data(), result.ptr);
  }
  return text;
}

template <class Pixel>
void write_series(const Image& image, const fs::path& folder, const fs::path& target) {
  using VolumeType = itk::Image<Pixel, 3>;
  using SliceType = itk::Image<Pixel, 2>;
  auto volume = VolumeType::New();
  typename VolumeType::SizeType size;
  typename VolumeType::SpacingType spacing;
  typename VolumeType::PointType origin;
  typename VolumeType::DirectionType direction;
  for (unsigned axis = 0; axis < 3; ++axis) {
    size[axis] = image.size[axis];
    spacing[axis] = image.spacing[static_cast<int>(axis)];
    origin[axis] = image.origin[static_cast<int>(axis)];
    for (unsigned column = 0; column < 3; ++column) direction(axis, column) = image.direction[3 * axis + column];
  }
  volume->SetRegions(size);
  volume->SetSpacing(spacing);
  volume->SetOrigin(origin);
  volume->SetDirection(direction);
  volume->Allocate();
  const std::vector<Pixel> values = convert_values<Pixel>(image, target);
  std::copy(values.begin(), values.end(), volume->GetBufferPointer());

  auto io = itk::GDCMImageIO::New();
  // One Study/Series/Frame-of-Reference UID for the whole series: the IO object generates
  // them once and reuses them for every slice it writes.
  io->KeepOriginalUIDOff();

  // GDCM writes Image Position / Orientation Patient from these tags; without them every
  // 2D slice would get the 2D origin and lose its place along the slice normal.
  const std::string orientation = decimal_string(image.direction[0]) + "\\" + decimal_string(image.direction[3]) +
                                  "\\" + decimal_string(image.direction[6]) + "\\" + decimal_string(image.direction[1]) +
                                  "\\" + decimal_string(image.direction[4]) + "\\" + decimal_string(image.direction[7]);
  std::vector<itk::MetaDataDictionary> dictionaries(image.size[2]);
  std::vector<itk::MetaDataDictionary*> dictionary_pointers;
  for (std::size_t k = 0; k < image.size[2]; ++k) {
    itk::MetaDataDictionary& dictionary = dictionaries[k];
    const Vector3 position = image.index_to_physical({0.0, 0.0, static_cast<double>(k)});
    // MR Image Storage carries the image-plane module (Secondary Capture may not).
    itk::EncapsulateMetaData<std::string>(dictionary, "0008|0060", "MR");
    itk::EncapsulateMetaData<std::string>(dictionary, "0008|0008", "DERIVED\\SECONDARY");
    itk::EncapsulateMetaData<std::string>(dictionary, "0020|0013", std::to_string(k + 1));
    itk::EncapsulateMetaData<std::string>(
        dictionary, "0020|0032",
        decimal_string(position.x) + "\\" + decimal_string(position.y) + "\\" + decimal_string(position.z));
    itk::EncapsulateMetaData<std::string>(dictionary, "0020|0037", orientation);
    itk::EncapsulateMetaData<std::string>(dictionary, "0018|0050", decimal_string(image.spacing.z));
    dictionary_pointers.push_back(&dictionary);
  }

  auto names = itk::NumericSeriesFileNames::New();
  names->SetSeriesFormat((folder / "slice%04d.dcm").string());
  names->SetStartIndex(1);
  names->SetEndIndex(static_cast<itk::SizeValueType>(image.size[2]));
  names->SetIncrementIndex(1);

  auto writer = itk::ImageSeriesWriter<VolumeType, SliceType>::New();
  writer->SetInput(volume);
  writer->SetImageIO(io);
  writer->SetFileNames(names->GetFileNames());
  writer->SetMetaDataDictionaryArray(&dictionary_pointers);
  try {
    writer->Update();
  } catch (const itk::ExceptionObject& exception) {
    throw Error(target.string() + ": cannot write the DICOM series: " + itk_message(exception));
  }
}

}  // namespace

namespace image_io_detail {

Image read_dicom_folder(const fs::path& folder) {
  gdcm::Trace::WarningOff();
  const std::string name = folder.string();
  auto names = itk::GDCMSeriesFileNames::New();
  std::vector<std::string> files;
  try {
    names->SetUseSeriesDetails(true);
    names->SetDirectory(name);
    const auto& series = names->GetSeriesUIDs();
    if (series.empty()) {
      throw Error(name + ": folder holds no DICOM series (a folder is read as DICOM; supported files: NIfTI, "
                         "MetaImage, NRRD, legacy VTK)");
    }
    // GDCM sorts the files of a series by their position along the slice normal.
    files = names->GetFileNames(series.front());
  } catch (const itk::ExceptionObject& exception) {
    throw Error(name + ": cannot scan the DICOM folder: " + itk_message(exception));
  }
  auto io = itk::GDCMImageIO::New();
  auto reader = itk::ImageSeriesReader<FloatImage>::New();
  reader->SetImageIO(io);
  reader->SetFileNames(files);
  try {
    reader->Update();
  } catch (const itk::ExceptionObject& exception) {
    throw Error(name + ": cannot read the DICOM series: " + itk_message(exception));
  }
  if (io->GetNumberOfComponents() != 1) {
    throw Error(name + ": DICOM series has " + std::to_string(io->GetNumberOfComponents()) +
                " components per voxel; only scalar images are supported");
  }
  const FloatImage& output = *reader->GetOutput();
  Image image;
  for (unsigned axis = 0; axis < 3; ++axis) {
    image.size[axis] = output.GetLargestPossibleRegion().GetSize()[axis];
    image.spacing[static_cast<int>(axis)] = output.GetSpacing()[axis];
    image.origin[static_cast<int>(axis)] = output.GetOrigin()[axis];
    for (unsigned column = 0; column < 3; ++column) {
      image.direction[3 * axis + column] = output.GetDirection()(axis, column);
    }
  }
  image.values.assign(output.GetBufferPointer(), output.GetBufferPointer() + image.voxel_count());
  return image;
}

}  // namespace image_io_detail

void write_dicom_series(const Image& image, const fs::path& folder, const std::string& pixel_type) {
  const QuietItk quiet;
  // GDCM warns on every slice it writes ("No PhotometricInterpretation found", before ITK sets it).
  gdcm::Trace::WarningOff();
  validate_image(image, folder.string().c_str());
  const PixelType type = parse_pixel_type(pixel_type, folder);
  if (type == PixelType::kFloat) {
    throw Error(folder.string() + ": DICOM stores integers; choose pixel_type uint8, int16 or uint16");
  }
  std::error_code error;
  if (fs::exists(folder, error) && !(fs::is_directory(folder, error) && fs::is_empty(folder, error))) {
    throw Error(folder.string() + ": exists and is not an empty folder; a DICOM series needs a folder of its own");
  }
  const fs::path parent = folder.parent_path().empty() ? fs::path(".") : folder.parent_path();
  if (!fs::is_directory(parent, error)) {
    throw Error(folder.string() + ": cannot write, folder " + parent.string() + " does not exist");
  }
  // The series is built in a sibling folder and renamed, so a reader never sees half a series.
  const fs::path temporary = temporary_sibling(folder);
  if (!fs::create_directory(temporary, error)) {
    throw Error(folder.string() + ": cannot create the temporary folder " + temporary.string() + ": " + error.message());
  }
  try {
    switch (type) {
      case PixelType::kUint8: write_series<std::uint8_t>(image, temporary, folder); break;
      case PixelType::kInt16: write_series<std::int16_t>(image, temporary, folder); break;
      case PixelType::kUint16: write_series<std::uint16_t>(image, temporary, folder); break;
      case PixelType::kFloat: break;
    }
    if (fs::exists(folder, error)) fs::remove(folder, error);
    fs::rename(temporary, folder, error);
    if (error) throw Error(folder.string() + ": cannot move the series into place: " + error.message());
  } catch (...) {
    fs::remove_all(temporary, error);
    throw;
  }
}

}  // namespace anatomesh
