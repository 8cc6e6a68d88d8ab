// Slice stacks: 2D files named by a folder, a printf pattern or a glob, stacked into one volume (ITK for the 2D formats, raw files by us).
#include "anatomesh/image_io/slice_stack.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <fstream>

#include <itkImage.h>
#include <itkImageFileReader.h>
#include <itkImageFileWriter.h>
#include <itkImageIOBase.h>
#include <itkImageIOFactory.h>

#include "anatomesh/core/error.h"
#include "anatomesh/image_io/image_io.h"
#include "image_io_internal.h"
#include "itk_support.h"

namespace anatomesh {
namespace {

namespace fs = std::filesystem;
using namespace image_io_detail;
using SliceImage = itk::Image<float, 2>;

constexpr const char* kSliceExtensions[] = {".png", ".tif", ".tiff", ".jpg", ".jpeg", ".bmp"};

std::string lowercase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

bool is_slice_file_name(const fs::path& path, bool raw_allowed) {
  const std::string extension = lowercase(path.extension().string());
  if (raw_allowed && extension == ".raw") return true;
  return std::find(std::begin(kSliceExtensions), std::end(kSliceExtensions), extension) != std::end(kSliceExtensions);
}

bool is_glob(const std::string& name) { return name.find_first_of("*?") != std::string::npos; }
bool is_printf(const std::string& name) { return name.find('%') != std::string::npos; }

// A printf pattern split around its one integer conversion, formatted without handing user
// text to snprintf as a format (a stray %s there would read garbage).
struct PrintfPattern {
  std::string prefix, conversion, suffix;

  static PrintfPattern parse(const std::string& pattern) {
    PrintfPattern parsed;
    std::size_t conversions = 0;
    std::string* part = &parsed.prefix;
    for (std::size_t n = 0; n < pattern.size(); ++n) {
      if (pattern[n] != '%') {
        *part += pattern[n];
        continue;
      }
      if (n + 1 < pattern.size() && pattern[n + 1] == '%') {
        *part += '%';
        ++n;
        continue;
      }
      std::size_t end = n + 1;
      while (end < pattern.size() && (std::isdigit(static_cast<unsigned char>(pattern[end])) || pattern[end] == '-' ||
                                      pattern[end] == '+' || pattern[end] == ' ' || pattern[end] == '0')) {
        ++end;
      }
      if (end >= pattern.size() || (pattern[end] != 'd' && pattern[end] != 'i' && pattern[end] != 'u')) {
        throw Error("slice pattern '" + pattern + "': only integer conversions (%d, %03d, %i, %u) are allowed");
      }
      parsed.conversion = pattern.substr(n, end - n) + "ld";
      ++conversions;
      part = &parsed.suffix;
      n = end;
    }
    if (conversions != 1) {
      throw Error("slice pattern '" + pattern + "': needs exactly one integer conversion such as %d or %03d, found " +
                  std::to_string(conversions));
    }
    return parsed;
  }

  std::string format(long index) const {
    char number[64];
    std::snprintf(number, sizeof number, conversion.c_str(), index);
    return prefix + number + suffix;
  }
};

bool glob_match(const char* pattern, const char* text) {
  // Iterative * backtracking: linear in practice for file names.
  const char* star = nullptr;
  const char* resume = nullptr;
  while (*text) {
    if (*pattern == '?' || *pattern == *text) {
      ++pattern;
      ++text;
    } else if (*pattern == '*') {
      star = pattern++;
      resume = text;
    } else if (star) {
      pattern = star + 1;
      text = ++resume;
    } else {
      return false;
    }
  }
  while (*pattern == '*') ++pattern;
  return *pattern == '\0';
}

// "slice2" before "slice10": digit runs compare by value.
bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
      std::size_t i_end = i, j_end = j;
      while (i_end < a.size() && std::isdigit(static_cast<unsigned char>(a[i_end]))) ++i_end;
      while (j_end < b.size() && std::isdigit(static_cast<unsigned char>(b[j_end]))) ++j_end;
      std::string x = a.substr(i, i_end - i), y = b.substr(j, j_end - j);
      x.erase(0, std::min(x.find_first_not_of('0'), x.size()));
      y.erase(0, std::min(y.find_first_not_of('0'), y.size()));
      if (x.size() != y.size()) return x.size() < y.size();
      if (x != y) return x < y;
      i = i_end;
      j = j_end;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

std::vector<fs::path> sorted_matches(const fs::path& folder, const std::string& glob, bool raw_allowed) {
  std::vector<fs::path> files;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(folder, error)) {
    if (!entry.is_regular_file(error)) continue;
    const std::string name = entry.path().filename().string();
    if (glob.empty() ? is_slice_file_name(entry.path(), raw_allowed) : glob_match(glob.c_str(), name.c_str())) {
      files.push_back(entry.path());
    }
  }
  if (error) throw Error(folder.string() + ": cannot list the folder: " + error.message());
  std::sort(files.begin(), files.end(),
            [](const fs::path& a, const fs::path& b) { return natural_less(a.filename().string(), b.filename().string()); });
  return files;
}

std::vector<fs::path> printf_files(const fs::path& folder, const std::string& pattern, const SliceStackOptions& options) {
  const PrintfPattern parsed = PrintfPattern::parse(pattern);
  const auto name = [&](long index) { return folder / parsed.format(index); };
  long first = 0;
  if (options.first_index) {
    first = *options.first_index;
  } else if (fs::exists(name(0))) {
    first = 0;
  } else if (fs::exists(name(1))) {
    first = 1;
  } else {
    throw Error((folder / pattern).string() + ": the slice pattern matches no file (tried " + name(0).string() + " and " +
                name(1).string() + ")");
  }
  std::vector<fs::path> files;
  if (options.last_index) {
    if (*options.last_index < first) {
      throw Error((folder / pattern).string() + ": last_index " + std::to_string(*options.last_index) + " is below first_index " +
                  std::to_string(first));
    }
    for (long index = first; index <= *options.last_index; ++index) {
      if (!fs::exists(name(index))) {
        throw Error(name(index).string() + ": slice " + std::to_string(index) + " of the range " + std::to_string(first) + ".." +
                    std::to_string(*options.last_index) + " is missing");
      }
      files.push_back(name(index));
    }
    return files;
  }
  for (long index = first; fs::exists(name(index)); ++index) files.push_back(name(index));
  if (files.empty()) throw Error(name(first).string() + ": first slice of the pattern is missing");
  // A gap in the numbering ends the consecutive run early; say so rather than silently
  // dropping the slices after it (they would be an object with a hole in the stack).
  for (long index = first + static_cast<long>(files.size()) + 1; index <= first + static_cast<long>(files.size()) + 8; ++index) {
    if (fs::exists(name(index))) {
      throw Error(name(first + static_cast<long>(files.size())).string() + ": slice " +
                  std::to_string(first + static_cast<long>(files.size())) + " is missing, but " + name(index).string() +
                  " exists; give first_index/last_index to read only part of the stack");
    }
  }
  return files;
}

std::size_t pixel_bytes(const std::string& type) {
  if (type == "uint8" || type == "int8") return 1;
  if (type == "uint16" || type == "int16") return 2;
  if (type == "uint32" || type == "int32" || type == "float") return 4;
  if (type == "double") return 8;
  throw Error("raw_pixel_type '" + type + "' is not one of: uint8, int8, uint16, int16, uint32, int32, float, double");
}

template <class T>
float decode(const unsigned char* bytes, bool swap) {
  return static_cast<float>(load_value<T>(bytes, swap));
}

struct Slice {
  std::size_t width = 0, height = 0;
  std::array<double, 2> spacing{1.0, 1.0};
  std::vector<float> values;
};

Slice read_raw_slice(const fs::path& file, const SliceStackOptions& options) {
  const std::size_t bytes_per_pixel = pixel_bytes(options.raw_pixel_type);
  const auto [width, height] = *options.raw_size;
  const std::size_t expected = options.raw_header_bytes + width * height * bytes_per_pixel;
  std::error_code error;
  const auto actual = fs::file_size(file, error);
  if (error) throw Error(file.string() + ": cannot read the raw slice: " + error.message());
  if (actual != expected) {
    throw Error(file.string() + ": raw slice has " + std::to_string(actual) + " bytes, but " + std::to_string(width) + "x" +
                std::to_string(height) + " " + options.raw_pixel_type + " pixels after a " +
                std::to_string(options.raw_header_bytes) + "-byte header need " + std::to_string(expected));
  }
  std::ifstream stream(file, std::ios::binary);
  std::vector<unsigned char> bytes(actual);
  stream.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(actual));
  if (!stream) throw Error(file.string() + ": cannot read the raw slice");
  const bool swap = (options.raw_endianness == RawEndianness::kBig) != (std::endian::native == std::endian::big);
  Slice slice;
  slice.width = width;
  slice.height = height;
  slice.values.resize(width * height);
  const unsigned char* data = bytes.data() + options.raw_header_bytes;
  const std::string& type = options.raw_pixel_type;
  for (std::size_t n = 0; n < slice.values.size(); ++n) {
    const unsigned char* at = data + n * bytes_per_pixel;
    float value = 0.0f;
    if (type == "uint8") value = decode<std::uint8_t>(at, false);
    else if (type == "int8") value = decode<std::int8_t>(at, false);
    else if (type == "uint16") value = decode<std::uint16_t>(at, swap);
    else if (type == "int16") value = decode<std::int16_t>(at, swap);
    else if (type == "uint32") value = decode<std::uint32_t>(at, swap);
    else if (type == "int32") value = decode<std::int32_t>(at, swap);
    else if (type == "float") value = decode<float>(at, swap);
    else value = decode<double>(at, swap);
    slice.values[n] = value;
  }
  return slice;
}

Slice read_itk_slice(const fs::path& file) {
  itk::ImageIOBase::Pointer io = itk::ImageIOFactory::CreateImageIO(file.string().c_str(), itk::IOFileModeEnum::ReadMode);
  if (!io) {
    throw Error(file.string() + ": not a 2D image format anatomesh can read (PNG, TIFF, JPEG, BMP); for headerless files "
                "give the raw slice size (slices.raw_size)");
  }
  if (image_extension(file) == ".png") check_png_structure(file, file.string());
  // A palette image's pixels are its indices, the labels of a label map: expanded to RGB they
  // came out as luminance (labels 1 and 2 as 182.4 and 18.4).
  io->SetExpandRGBPalette(false);
  try {
    io->SetFileName(file.string());
    io->ReadImageInformation();
  } catch (const itk::ExceptionObject& exception) {
    throw Error(file.string() + ": cannot read the slice header: " + itk_message(exception));
  }
  for (unsigned d = 2; d < io->GetNumberOfDimensions(); ++d) {
    if (io->GetDimensions(d) > 1) throw Error(file.string() + ": not a 2D slice (" + std::to_string(io->GetNumberOfDimensions()) + "D)");
  }
  auto reader = itk::ImageFileReader<SliceImage>::New();
  reader->SetImageIO(io);
  reader->SetFileName(file.string());
  try {
    reader->Update();  // colour pixels are converted to their luminance by ITK
  } catch (const itk::ExceptionObject& exception) {
    throw Error(file.string() + ": cannot read the slice: " + itk_message(exception));
  }
  const SliceImage& image = *reader->GetOutput();
  Slice slice;
  const auto size = image.GetLargestPossibleRegion().GetSize();
  slice.width = size[0];
  slice.height = size[1];
  slice.spacing = {image.GetSpacing()[0], image.GetSpacing()[1]};
  slice.values.assign(image.GetBufferPointer(), image.GetBufferPointer() + slice.width * slice.height);
  return slice;
}

bool is_raw(const fs::path& file, const SliceStackOptions& options) {
  if (!options.raw_size) return false;
  return !is_slice_file_name(file, false);
}

void check_options(const fs::path& path, const SliceStackOptions& options) {
  const std::string name = path.string();
  if (!(options.slice_spacing > 0.0) || !std::isfinite(options.slice_spacing)) {
    throw Error(name + ": slice_spacing must be a positive number of millimetres");
  }
  if (options.pixel_spacing) {
    for (const double s : *options.pixel_spacing) {
      if (!(s > 0.0) || !std::isfinite(s)) throw Error(name + ": pixel_spacing values must be positive millimetres");
    }
  }
  if (options.raw_size && ((*options.raw_size)[0] == 0 || (*options.raw_size)[1] == 0)) {
    throw Error(name + ": raw_size must be two positive pixel counts (width height)");
  }
  if (options.raw_size) pixel_bytes(options.raw_pixel_type);
}

// A header or a DICOM folder is a volume for read_image().
bool is_volume_path(const fs::path& path) {
  const std::string extension = image_extension(path);
  if (extension == ".nhdr" || extension == ".nrrd" || extension == ".mhd" || extension == ".mha" || extension == ".nii" ||
      extension == ".nii.gz") {
    return true;
  }
  std::error_code error;
  if (!fs::is_directory(path, error) || looks_like_slice_stack(path)) return false;
  // A folder without 2D slice files is a DICOM series when it holds DICOM-like files (.dcm,
  // .ima or no extension, as scanners write them); otherwise it is an empty slice folder.
  for (const auto& entry : fs::directory_iterator(path, error)) {
    if (!entry.is_regular_file(error)) continue;
    const std::string extension = lowercase(entry.path().extension().string());
    if (extension.empty() || extension == ".dcm" || extension == ".ima") return true;
  }
  return false;
}

template <class Pixel>
void write_one_slice(const Image& image, std::size_t k, const fs::path& file) {
  using Output = itk::Image<Pixel, 2>;
  auto slice = Output::New();
  typename Output::SizeType size;
  size[0] = image.size[0];
  size[1] = image.size[1];
  slice->SetRegions(size);
  typename Output::SpacingType spacing;
  spacing[0] = image.spacing.x;
  spacing[1] = image.spacing.y;
  slice->SetSpacing(spacing);
  slice->Allocate();
  Image one;
  one.size = {image.size[0], image.size[1], 1};
  one.values.assign(image.values.begin() + static_cast<long>(k * image.size[0] * image.size[1]),
                    image.values.begin() + static_cast<long>((k + 1) * image.size[0] * image.size[1]));
  const std::vector<Pixel> values = convert_values<Pixel>(one, file);
  std::copy(values.begin(), values.end(), slice->GetBufferPointer());
  auto writer = itk::ImageFileWriter<Output>::New();
  writer->SetFileName(file.string());
  writer->SetInput(slice);
  try {
    writer->Update();
  } catch (const itk::ExceptionObject& exception) {
    throw Error(file.string() + ": cannot write the slice: " + itk_message(exception));
  }
}

}  // namespace

void write_slice_stack(const Image& image, const fs::path& pattern, const std::string& pixel_type, long first_index) {
  validate_image(image, pattern.string().c_str());
  const PrintfPattern parsed = PrintfPattern::parse(pattern.filename().string());
  const std::size_t dot = parsed.suffix.rfind('.');
  const std::string extension = lowercase(dot == std::string::npos ? std::string() : parsed.suffix.substr(dot));
  const PixelType type = parse_pixel_type(pixel_type, pattern);
  const bool png = extension == ".png";
  if (!png && extension != ".tif" && extension != ".tiff") {
    throw Error(pattern.string() + ": slices are written as .png or .tif/.tiff, not '" + extension + "'");
  }
  if ((png && type != PixelType::kUint8 && type != PixelType::kUint16) || type == PixelType::kInt16) {
    throw Error(pattern.string() + ": pixel type " + pixel_type + " cannot be written to " + extension + " slices");
  }
  const QuietItk quiet;
  for (std::size_t k = 0; k < image.size[2]; ++k) {
    const fs::path file = pattern.parent_path() / parsed.format(first_index + static_cast<long>(k));
    switch (type) {
      case PixelType::kUint8: write_one_slice<std::uint8_t>(image, k, file); break;
      case PixelType::kUint16: write_one_slice<std::uint16_t>(image, k, file); break;
      case PixelType::kFloat: write_one_slice<float>(image, k, file); break;
      case PixelType::kInt16: break;
    }
  }
}

bool looks_like_slice_stack(const fs::path& path) {
  const std::string name = path.filename().string();
  if (is_glob(name) || is_printf(name)) return true;
  std::error_code error;
  if (!fs::is_directory(path, error)) return false;
  for (const auto& entry : fs::directory_iterator(path, error)) {
    if (entry.is_regular_file(error) && is_slice_file_name(entry.path(), true)) return true;
  }
  return false;
}

std::vector<fs::path> slice_stack_files(const fs::path& path, const SliceStackOptions& options) {
  check_options(path, options);
  if (is_volume_path(path)) {
    if (!fs::exists(path)) throw Error(path.string() + ": file not found");
    return {path};
  }
  fs::path folder = path;
  std::string pattern = options.pattern;
  std::error_code error;
  if (!fs::is_directory(path, error)) {
    const std::string name = path.filename().string();
    if (!is_glob(name) && !is_printf(name)) {
      throw Error(path.string() + (fs::exists(path, error) ? ": not" : ": not found; expected") +
                  " a slice folder, a slice file pattern (with % or *) or a volume header");
    }
    folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
    pattern = name;
  }
  if (!fs::is_directory(folder, error)) throw Error(folder.string() + ": slice folder not found");

  std::vector<fs::path> files;
  if (is_printf(pattern)) {
    files = printf_files(folder, pattern, options);
  } else {
    files = sorted_matches(folder, pattern, options.raw_size.has_value());
    if (files.empty()) {
      throw Error(pattern.empty() ? folder.string() + ": the folder holds no slice files (.png, .tif, .tiff, .jpg, .jpeg, .bmp" +
                                        std::string(options.raw_size ? ", .raw" : "") + ")"
                                  : (folder / pattern).string() + ": the slice pattern matches no file");
    }
    if (options.first_index || options.last_index) {
      const long first = options.first_index.value_or(0);
      const long last = options.last_index.value_or(static_cast<long>(files.size()) - 1);
      if (first < 0 || last < first || last >= static_cast<long>(files.size())) {
        throw Error(folder.string() + ": slice range " + std::to_string(first) + ".." + std::to_string(last) + " is outside the " +
                    std::to_string(files.size()) + " files found (positions 0.." + std::to_string(files.size() - 1) + ")");
      }
      files = std::vector<fs::path>(files.begin() + first, files.begin() + last + 1);
    }
  }
  return files;
}

Image read_slice_stack(const fs::path& path, const SliceStackOptions& options) {
  const std::vector<fs::path> files = slice_stack_files(path, options);
  if (is_volume_path(path)) return read_image(path);
  if (files.size() < 2) {
    throw Error(path.string() + ": a slice stack needs at least two slices, found " + std::to_string(files.size()) + " (" +
                files.front().string() + ")");
  }
  const QuietItk quiet;
  Image image;
  Slice first;
  for (std::size_t k = 0; k < files.size(); ++k) {
    Slice slice = is_raw(files[k], options) ? read_raw_slice(files[k], options) : read_itk_slice(files[k]);
    if (k == 0) {
      first = slice;
      if (first.width < 2 || first.height < 2) {
        throw Error(files[k].string() + ": slice of " + std::to_string(first.width) + "x" + std::to_string(first.height) +
                    " pixels; a slice needs at least 2x2");
      }
      image.size = {first.width, first.height, files.size()};
      image.values.resize(image.voxel_count());
    } else if (slice.width != first.width || slice.height != first.height) {
      throw Error(files[k].string() + ": slice of " + std::to_string(slice.width) + "x" + std::to_string(slice.height) +
                  " pixels, but the first slice " + files[0].string() + " has " + std::to_string(first.width) + "x" +
                  std::to_string(first.height) + "; every slice of a stack must have the same size");
    }
    std::copy(slice.values.begin(), slice.values.end(), image.values.begin() + static_cast<long>(k * first.width * first.height));
  }
  const std::array<double, 2> in_plane = options.pixel_spacing.value_or(first.spacing);
  image.spacing = {in_plane[0], in_plane[1], options.slice_spacing};
  validate_image(image, path.string().c_str());
  return image;
}

}  // namespace anatomesh
