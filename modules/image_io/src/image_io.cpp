// read_image / write_image: NIfTI, MetaImage and NRRD through ITK's image IO, converted to anatomesh::Image.
//
// Physical space is ITK's LPS; NIfTI's RAS is converted by ITK on read and write, and we keep
// what ITK reports (see image_io.h).
#include "anatomesh/image_io/image_io.h"

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <optional>
#include <string>

#include <itkImage.h>
#include <itkImageFileReader.h>
#include <itkImageFileWriter.h>
#include <itkImageIOBase.h>
#include <itkImageIOFactory.h>
#include <itkMetaImageIO.h>
#include <itkNiftiImageIO.h>
#include <itkNrrdImageIO.h>

#include "image_io_internal.h"
#include "itk_support.h"

namespace anatomesh {
namespace {

namespace fs = std::filesystem;
using namespace image_io_detail;
using FloatImage = itk::Image<float, 3>;

constexpr const char* kSupportedFormats =
    "NIfTI (.nii, .nii.gz), MetaImage (.mha, .mhd), NRRD (.nrrd, .nhdr), legacy VTK structured points (.vtk) "
    "and DICOM series folders";

// Metadata checks before any voxel is read, so a 4D or vector file fails with a clear message.
void check_image_information(itk::ImageIOBase& io, const std::string& name) {
  const unsigned dimensions = io.GetNumberOfDimensions();
  std::string size_text;
  for (unsigned d = 0; d < dimensions; ++d) size_text += (d ? "x" : "") + std::to_string(io.GetDimensions(d));
  if (dimensions < 3) {
    throw Error(name + ": 2D image (" + size_text + "); anatomesh needs a 3D volume");
  }
  for (unsigned d = 3; d < dimensions; ++d) {
    if (io.GetDimensions(d) > 1) {
      throw Error(name + ": " + std::to_string(dimensions) + "D image (" + size_text +
                  "); anatomesh reads a single 3D volume");
    }
  }
  const unsigned components = io.GetNumberOfComponents();
  if (components != 1) {
    throw Error(name + ": " + std::to_string(components) + " components per voxel (" +
                itk::ImageIOBase::GetPixelTypeAsString(io.GetPixelType()) + " of " +
                itk::ImageIOBase::GetComponentTypeAsString(io.GetComponentType()) +
                "); only scalar images are supported");
  }
}

Image from_itk(const FloatImage& itk_image) {
  Image image;
  const auto region = itk_image.GetLargestPossibleRegion();
  for (unsigned axis = 0; axis < 3; ++axis) {
    image.size[axis] = region.GetSize()[axis];
    image.spacing[static_cast<int>(axis)] = itk_image.GetSpacing()[axis];
    image.origin[static_cast<int>(axis)] = itk_image.GetOrigin()[axis];
  }
  const auto& direction = itk_image.GetDirection();
  for (unsigned row = 0; row < 3; ++row) {
    for (unsigned column = 0; column < 3; ++column) image.direction[3 * row + column] = direction(row, column);
  }
  const float* buffer = itk_image.GetBufferPointer();
  image.values.assign(buffer, buffer + image.voxel_count());
  return image;
}

// Removes a file when it goes out of scope.
class TemporaryFile {
 public:
  explicit TemporaryFile(fs::path path) : path_(std::move(path)) {}
  ~TemporaryFile() {
    std::error_code error;
    fs::remove(path_, error);
  }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// A MetaImage header's ElementDataFile, when it names one file (not LOCAL, a LIST or a pattern),
// must exist beside it: ITK's message named the header and said only "No such file or directory".
void require_meta_data_file(const fs::path& header, const std::string& name) {
  std::ifstream stream(header, std::ios::binary);
  std::string line;
  while (std::getline(stream, line)) {
    const std::size_t equals = line.find('=');
    if (equals == std::string::npos) continue;
    std::string key = line.substr(0, equals);
    key.erase(key.find_last_not_of(" \t") + 1);
    key.erase(0, key.find_first_not_of(" \t"));
    if (key != "ElementDataFile") continue;
    std::string value = line.substr(equals + 1);
    value.erase(0, value.find_first_not_of(" \t"));
    value.erase(value.find_last_not_of(" \t\r") + 1);
    if (value.empty() || value == "LOCAL" || value.rfind("LIST", 0) == 0 || value.find('%') != std::string::npos ||
        value.find(' ') != std::string::npos) {
      return;
    }
    const fs::path data = fs::path(value).is_absolute() ? fs::path(value) : header.parent_path() / value;
    std::error_code error;
    if (!fs::is_regular_file(data, error)) {
      throw Error(name + ": its data file " + data.string() + " (ElementDataFile) does not exist");
    }
    return;
  }
}

// `path` is the file ITK opens; `name` the one the user gave, for messages.
Image read_with_itk(const fs::path& path, const std::string& name, const QuietItk& quiet) {
  const std::string extension = image_extension(path);
  if (extension == ".nii" || extension == ".nii.gz") check_nifti_file(path, name);
  itk::ImageIOBase::Pointer io = itk::ImageIOFactory::CreateImageIO(path.string().c_str(), itk::IOFileModeEnum::ReadMode);
  if (!io) {
    throw Error(name + ": not an image format anatomesh can read (supported: " + kSupportedFormats + ")");
  }
  if (extension == ".mhd") require_meta_data_file(path, name);
  if (extension == ".png") check_png_structure(path, name);
  try {
    io->SetFileName(path.string());
    io->ReadImageInformation();
  } catch (const itk::ExceptionObject& exception) {
    throw Error(name + ": cannot read the image header: " + itk_message(exception));
  }
  check_image_information(*io, name);
  auto reader = itk::ImageFileReader<FloatImage>::New();
  reader->SetImageIO(io);
  reader->SetFileName(path.string());
  try {
    reader->Update();
  } catch (const itk::ExceptionObject& exception) {
    throw Error(name + ": cannot read the image data: " + itk_message(exception));
  }
  // MetaIO reports a short or missing data file only on std::cerr (captured by QuietItk).
  const std::string complaints = quiet.text();
  if (complaints.find("not read completely") != std::string::npos) {
    throw Error(name + ": the image data is shorter than its header says (" +
                complaints.substr(0, complaints.find('\n')) + ")");
  }
  Image image = from_itk(*reader->GetOutput());
  if (extension == ".mhd" || extension == ".mha") {
    if (auto voxels = read_compressed_meta_voxels(path, image.voxel_count())) image.values = std::move(*voxels);
  }
  return image;
}

Image read_with_itk(const fs::path& path, const QuietItk& quiet) {
  const std::string extension = image_extension(path);
  if (extension == ".nrrd" || extension == ".nhdr") {
    if (const std::optional<std::string> repaired = repaired_nrrd(path)) {
      const TemporaryFile header(fs::temp_directory_path() / temporary_sibling(path).filename());
      std::ofstream stream(header.path(), std::ios::binary);
      stream.write(repaired->data(), static_cast<std::streamsize>(repaired->size()));
      stream.close();
      if (!stream) throw Error(path.string() + ": cannot write a repaired copy of the header to " + header.path().string());
      return read_with_itk(header.path(), path.string(), quiet);
    }
  }
  return read_with_itk(path, path.string(), quiet);
}

// The checks every format shares, after reading.
void check_read_image(const Image& image, const std::string& name) {
  const std::string size_text =
      std::to_string(image.size[0]) + "x" + std::to_string(image.size[1]) + "x" + std::to_string(image.size[2]);
  if (image.voxel_count() == 0) throw Error(name + ": empty image (" + size_text + ")");
  // One voxel thick is a slice, not a volume: an iso-surface of it is two parallel sheets.
  if (image.size[0] == 1 || image.size[1] == 1 || image.size[2] == 1) {
    throw Error(name + ": 2D image (" + size_text + "); anatomesh needs a 3D volume");
  }
  validate_image(image, name.c_str());
}

template <class Pixel>
void write_with_itk(const Image& image, const fs::path& path, itk::ImageIOBase* io, const fs::path& target) {
  using ItkImage = itk::Image<Pixel, 3>;
  auto itk_image = ItkImage::New();
  typename ItkImage::SizeType size;
  typename ItkImage::SpacingType spacing;
  typename ItkImage::PointType origin;
  typename ItkImage::DirectionType direction;
  for (unsigned axis = 0; axis < 3; ++axis) {
    size[axis] = image.size[axis];
    spacing[axis] = image.spacing[static_cast<int>(axis)];
    origin[axis] = image.origin[static_cast<int>(axis)];
    for (unsigned column = 0; column < 3; ++column) direction(axis, column) = image.direction[3 * axis + column];
  }
  itk_image->SetRegions(size);
  itk_image->SetSpacing(spacing);
  itk_image->SetOrigin(origin);
  itk_image->SetDirection(direction);
  itk_image->Allocate();
  const std::vector<Pixel> values = convert_values<Pixel>(image, target);
  std::copy(values.begin(), values.end(), itk_image->GetBufferPointer());

  auto writer = itk::ImageFileWriter<ItkImage>::New();
  writer->SetImageIO(io);
  writer->SetFileName(path.string());
  writer->SetInput(itk_image);
  // zlib: label maps shrink 20-50x at a small cost in time; .nii.gz is compressed by its name.
  writer->SetUseCompression(true);
  try {
    writer->Update();
  } catch (const itk::ExceptionObject& exception) {
    throw Error(target.string() + ": cannot write the image: " + itk_message(exception));
  }
}

}  // namespace

Image read_image(const fs::path& path) {
  return naming_the_file_when_memory_runs_out(path.string(), [&] {
    const QuietItk quiet;
    const std::string name = path.string();
    std::error_code error;
    if (!fs::exists(path, error)) throw Error(name + ": file not found");
    Image image;
    if (fs::is_directory(path, error)) {
      image = read_dicom_folder(path);
    } else if (image_extension(path) == ".vtk") {
      image = read_legacy_vtk(path);
    } else {
      image = read_with_itk(path, quiet);
    }
    check_read_image(image, name);
    return image;
  });
}

void write_image(const Image& image, const fs::path& path, const std::string& pixel_type) {
  const QuietItk quiet;
  validate_image(image, path.string().c_str());
  const PixelType type = parse_pixel_type(pixel_type, path);
  const std::string extension = image_extension(path);
  itk::ImageIOBase::Pointer io;
  if (extension == ".nii" || extension == ".nii.gz") {
    io = itk::NiftiImageIO::New();
  } else if (extension == ".mha" || extension == ".mhd") {
    auto meta_io = itk::MetaImageIO::New();
    // 17 significant digits: origin and direction read back bit-exact.
    meta_io->SetDoublePrecision(17);
    io = meta_io;
  } else if (extension == ".nrrd") {
    io = itk::NrrdImageIO::New();
  } else if (extension != ".vtk") {
    throw Error(path.string() + ": cannot choose an image format from the extension '" + extension +
                "'; use .nii, .nii.gz, .mha, .mhd, .nrrd or .vtk");
  }
  write_through_temporary_folder(path, [&](const fs::path& temporary) {
    if (!io) {
      write_legacy_vtk(image, temporary, type);
      return;
    }
    switch (type) {
      case PixelType::kUint8: write_with_itk<std::uint8_t>(image, temporary, io, path); break;
      case PixelType::kInt16: write_with_itk<std::int16_t>(image, temporary, io, path); break;
      case PixelType::kUint16: write_with_itk<std::uint16_t>(image, temporary, io, path); break;
      case PixelType::kFloat: write_with_itk<float>(image, temporary, io, path); break;
    }
  });
}

}  // namespace anatomesh
