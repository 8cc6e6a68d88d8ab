// Format-independent pieces of image_io: pixel-type names, extensions and writes through a temporary folder.
#include <algorithm>
#include <atomic>
#include <cctype>
#include <fstream>
#include <sstream>
#include <random>
#include <system_error>

#include "image_io_internal.h"

namespace anatomesh::image_io_detail {

PixelType parse_pixel_type(const std::string& name, const std::filesystem::path& target) {
  if (name == "uint8") return PixelType::kUint8;
  if (name == "int16") return PixelType::kInt16;
  if (name == "uint16") return PixelType::kUint16;
  if (name == "float") return PixelType::kFloat;
  throw Error(target.string() + ": unknown pixel_type '" + name + "'; choose uint8, int16, uint16 or float");
}

const char* pixel_type_name(PixelType type) {
  switch (type) {
    case PixelType::kUint8: return "uint8";
    case PixelType::kInt16: return "int16";
    case PixelType::kUint16: return "uint16";
    case PixelType::kFloat: return "float";
  }
  return "?";
}

std::string voxel_name(const Image& image, std::size_t linear_index) {
  const std::size_t i = linear_index % image.size[0];
  const std::size_t j = (linear_index / image.size[0]) % image.size[1];
  const std::size_t k = linear_index / (image.size[0] * image.size[1]);
  return std::to_string(i) + " " + std::to_string(j) + " " + std::to_string(k);
}

std::string image_extension(const std::filesystem::path& path) {
  std::string name = path.filename().string();
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (name.size() > 7 && name.ends_with(".nii.gz")) return ".nii.gz";
  const std::size_t dot = name.rfind('.');
  return dot == std::string::npos ? std::string() : name.substr(dot);
}

std::filesystem::path temporary_sibling(const std::filesystem::path& target) {
  static std::atomic<unsigned> counter{0};
  std::random_device random;
  const std::filesystem::path folder = target.parent_path().empty() ? std::filesystem::path(".") : target.parent_path();
  // The target's name comes last so the extension, which picks the format, is kept.
  return folder / (".anatomesh-write-" + std::to_string(random()) + "-" + std::to_string(counter++) + "-" +
                   target.filename().string());
}

void write_through_temporary_folder(const std::filesystem::path& target,
                                    const std::function<void(const std::filesystem::path&)>& write) {
  namespace fs = std::filesystem;
  const fs::path folder = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::error_code error;
  if (!fs::is_directory(folder, error)) {
    throw Error(target.string() + ": cannot write, folder " + folder.string() + " does not exist");
  }
  const fs::path temporary = temporary_sibling(target);
  if (!fs::create_directory(temporary, error)) {
    throw Error(target.string() + ": cannot create the temporary folder " + temporary.string() + ": " + error.message());
  }
  try {
    write(temporary / target.filename());
    std::vector<fs::path> produced;
    for (const auto& entry : fs::directory_iterator(temporary)) produced.push_back(entry.path());
    // Data files first, the named target last: readers look for the target.
    std::stable_partition(produced.begin(), produced.end(),
                          [&](const fs::path& p) { return p.filename() != target.filename(); });
    for (const fs::path& file : produced) {
      fs::rename(file, folder / file.filename(), error);
      if (error) {
        throw Error(target.string() + ": cannot move " + file.string() + " into place: " + error.message());
      }
    }
  } catch (...) {
    fs::remove_all(temporary, error);
    throw;
  }
  fs::remove_all(temporary, error);
}

std::optional<std::string> repaired_nrrd(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  if (!stream) return std::nullopt;
  std::ostringstream contents;
  contents << stream.rdbuf();
  const std::string text = contents.str();
  if (text.rfind("NRRD", 0) != 0) return std::nullopt;

  // The header ends at the first empty line (attached data follows) or at the end of the file.
  std::vector<std::string> lines;
  std::size_t position = 0;
  std::size_t data_start = std::string::npos;
  while (position < text.size()) {
    std::size_t end = text.find('\n', position);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(position, end - position);
    position = end + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) {
      data_start = std::min(position, text.size());
      break;
    }
    lines.push_back(std::move(line));
  }
  const auto field = [](const std::string& line) -> std::string {
    if (line.empty() || line[0] == '#') return {};
    const std::size_t colon = line.find(": ");
    return colon == std::string::npos ? std::string() : line.substr(0, colon);
  };
  bool has_space = false, has_spacings = false, has_directions = false;
  for (const std::string& line : lines) {
    const std::string key = field(line);
    has_space |= key == "space" || key == "space dimension";
    has_spacings |= key == "spacings";
    has_directions |= key == "space directions";
  }
  if (!has_space || !has_spacings || has_directions) return std::nullopt;

  const std::string folder = std::filesystem::absolute(path).parent_path().string();
  if (folder.find('%') != std::string::npos) return std::nullopt;  // would break a data-file format string
  const auto absolute = [&](const std::string& name) { return name.empty() || name[0] == '/' ? name : folder + "/" + name; };
  std::string out;
  bool in_file_list = false;
  for (const std::string& line : lines) {
    if (in_file_list) {
      out += absolute(line) + "\n";
      continue;
    }
    const std::string key = field(line);
    if (key == "space" || key == "space dimension" || key == "space units" || key == "space origin") continue;
    if (key == "data file" || key == "datafile") {
      const std::string value = line.substr(key.size() + 2);
      if (value.rfind("LIST", 0) == 0) {
        in_file_list = true;
        out += line + "\n";
      } else {
        out += key + ": " + absolute(value) + "\n";
      }
      continue;
    }
    out += line + "\n";
  }
  if (data_start != std::string::npos) {
    out += "\n";
    out.append(text, data_start, std::string::npos);
  }
  return out;
}

}  // namespace anatomesh::image_io_detail
