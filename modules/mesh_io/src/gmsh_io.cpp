// Gmsh MSH 4.1 ASCII: writing tetrahedra and boundary triangles as physical volumes and
// surfaces, and reading triangles (type 2) and tetrahedra (type 4) from any 4.1 file, ASCII or
// binary.
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <limits>
#include <map>
#include <unordered_map>

#include "formats.h"
#include "text_io.h"

namespace anatomesh::mesh_io_detail {
namespace {

constexpr int kGmshTriangle = 2;
constexpr int kGmshTetrahedron = 4;

// Node tags may be sparse; a dense table is used when they are compact enough.
class NodeTable {
 public:
  void reserve(std::int64_t min_tag, std::int64_t max_tag, std::size_t count) {
    if (min_tag >= 0 && max_tag >= min_tag && static_cast<std::uint64_t>(max_tag - min_tag) <= 4 * count + 1024) {
      offset_ = min_tag;
      dense_.assign(static_cast<std::size_t>(max_tag - min_tag + 1), kMissing);
    }
  }
  void add(std::int64_t tag, std::uint32_t index) {
    if (!dense_.empty() && tag >= offset_ && tag - offset_ < static_cast<std::int64_t>(dense_.size())) {
      dense_[static_cast<std::size_t>(tag - offset_)] = index;
    } else {
      sparse_[tag] = index;
    }
  }
  std::uint32_t find(std::int64_t tag) const {
    if (!dense_.empty() && tag >= offset_ && tag - offset_ < static_cast<std::int64_t>(dense_.size())) {
      const std::uint32_t index = dense_[static_cast<std::size_t>(tag - offset_)];
      if (index != kMissing) return index;
    }
    const auto found = sparse_.find(tag);
    return found == sparse_.end() ? kMissing : found->second;
  }
  static constexpr std::uint32_t kMissing = std::numeric_limits<std::uint32_t>::max();

 private:
  std::int64_t offset_ = 0;
  std::vector<std::uint32_t> dense_;
  std::unordered_map<std::int64_t, std::uint32_t> sparse_;
};

// Nodes of each Gmsh element type (the MSH 4.1 reference's list, up to the second-order
// pyramid); a binary file gives no line to skip an element by, so a type must be known to be
// skipped. 0: not known.
int gmsh_element_nodes(std::int64_t type) {
  static constexpr int kNodes[] = {0, 2, 3, 4, 4, 8, 6, 5, 3, 6, 9, 10, 27, 18, 14, 1, 8, 20, 15, 13};
  return type > 0 && type < static_cast<std::int64_t>(std::size(kNodes)) ? kNodes[type] : 0;
}

// ASCII MSH 4.1: whitespace-separated numbers, errors by line.
class TextSource {
 public:
  TextSource(TextScanner& scanner, const std::filesystem::path& path) : scanner_(scanner), path_(path) {}
  std::string_view section() { return scanner_.next_token(); }
  std::int64_t tag(const char* what) { return scanner_.next_integer(what); }
  std::int64_t wide_tag(const char* what) { return scanner_.next_integer(what); }
  std::uint64_t count(const char* what) {
    const std::int64_t count = scanner_.next_integer(what);
    if (count < 0) scanner_.fail_at_line(std::string("negative ") + what);
    return static_cast<std::uint64_t>(count);
  }
  double real(const char* what) { return scanner_.next_double(what); }
  void expect_end(std::string_view section) {
    const std::string end = "$End" + std::string(section.substr(1));
    const std::string_view token = scanner_.next_token();
    if (token != end) scanner_.fail_at_line("expected " + end + ", found '" + std::string(token.substr(0, 40)) + "'");
  }
  // Past the line "$End<name>".
  void skip_section(std::string_view section) {
    const std::string end = "$End" + std::string(section.substr(1));
    std::string_view line;
    while (scanner_.next_line(line)) {
      if (line == end) return;
    }
    fail(path_, "section " + std::string(section) + " has no " + end);
  }
  // Gmsh writes one element per line, so elements of any type are skipped by line.
  void skip_elements(std::int64_t, std::uint64_t count) {
    std::string_view line;
    for (std::uint64_t e = 0; e < count; ++e) {
      if (!scanner_.next_line(line)) fail(path_, "file ends inside $Elements");
    }
  }
  [[noreturn]] void error(const std::string& message) const { scanner_.fail_at_line(message); }

 private:
  TextScanner& scanner_;
  const std::filesystem::path& path_;
};

// Binary MSH 4.1 (meshio's and `gmsh -bin`'s default): section names and $PhysicalNames are text,
// the rest native-endian ints (4 bytes: entity tags and dimensions, element types), size_t (8:
// counts, node and element tags) and doubles; a file written on a machine of the other byte
// order is read too (its "1" in $MeshFormat says). Errors by byte offset.
class BinarySource {
 public:
  BinarySource(std::string_view bytes, std::size_t position, const std::filesystem::path& path)
      : bytes_(bytes), position_(position), path_(path) {}
  // The next line that is not blank, without its end of line; the position is then past it.
  std::string_view section() {
    while (position_ < bytes_.size() && (bytes_[position_] == '\n' || bytes_[position_] == '\r' || bytes_[position_] == ' ')) ++position_;
    const std::size_t end = std::min(bytes_.find('\n', position_), bytes_.size());
    std::string_view text = bytes_.substr(position_, end - position_);
    position_ = std::min(end + 1, bytes_.size());  // binary data starts after the '\n'
    while (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    return text;
  }
  template <class T>
  T value(const char* what) {
    if (bytes_.size() - position_ < sizeof(T)) error(std::string("the file ends inside ") + what);
    T result;
    std::memcpy(&result, bytes_.data() + position_, sizeof(T));
    position_ += sizeof(T);
    return swap_ ? swapped(result) : result;
  }
  // The int 1 after the format line, in the writer's byte order: it sets the order to read in.
  void read_byte_order_mark() {
    const auto one = value<std::int32_t>("the byte-order mark");
    if (one == 1) return;
    if (swapped(one) != 1) error("the byte-order mark of $MeshFormat is not 1 in either byte order");
    swap_ = true;
  }
  std::int64_t tag(const char* what) { return value<std::int32_t>(what); }
  std::int64_t wide_tag(const char* what) { return static_cast<std::int64_t>(value<std::uint64_t>(what)); }
  std::uint64_t count(const char* what) {
    const std::uint64_t count = value<std::uint64_t>(what);
    // Every counted item takes at least four bytes: a count beyond the file is a corrupt one.
    if (count > (bytes_.size() - position_) / 4) error(std::string(what) + " " + std::to_string(count) + " exceeds the file");
    return count;
  }
  double real(const char* what) { return value<double>(what); }
  void expect_end(std::string_view section) {
    const std::string end = "$End" + std::string(section.substr(1));
    const std::string_view found = this->section();
    if (found != end) error("expected " + end + ", found '" + std::string(found.substr(0, 40)) + "'");
  }
  // Past "$End<name>", for the sections not read, text ($PhysicalNames) or binary alike.
  void skip_section(std::string_view section) {
    const std::string end = "\n$End" + std::string(section.substr(1));
    const std::size_t found = bytes_.find(end, position_);
    if (found == std::string_view::npos) error("section " + std::string(section) + " has no $End" + std::string(section.substr(1)));
    position_ = found + end.size();
  }
  void skip_elements(std::int64_t type, std::uint64_t count) {
    const int nodes = gmsh_element_nodes(type);
    if (nodes == 0) error("element type " + std::to_string(type) + " is not one this reader knows, so it cannot be skipped");
    const std::uint64_t bytes = count * (1 + static_cast<std::uint64_t>(nodes)) * sizeof(std::uint64_t);
    if (bytes > bytes_.size() - position_) error("the file ends inside $Elements");
    position_ += bytes;
  }
  [[noreturn]] void error(const std::string& message) const {
    fail(path_, "binary MSH, byte " + std::to_string(position_) + ": " + message);
  }

 private:
  template <class T>
  static T swapped(T value) {
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));
    std::reverse(raw, raw + sizeof(T));
    std::memcpy(&value, raw, sizeof(T));
    return value;
  }

  std::string_view bytes_;
  std::size_t position_;
  const std::filesystem::path& path_;
  bool swap_ = false;
};

// The sections after $MeshFormat, in either encoding.
template <class Source>
TetMesh read_sections(Source& source, const std::filesystem::path& path) {
  TetMesh mesh;
  // (dimension, entity tag) -> label: the entity's first physical tag, else its own tag.
  std::map<std::pair<int, std::int64_t>, std::int32_t> entity_labels;
  NodeTable nodes;
  bool seen_nodes = false;
  bool seen_elements = false;
  for (std::string_view section = source.section(); !section.empty(); section = source.section()) {
    if (section.front() != '$') source.error("expected a $Section, found '" + std::string(section.substr(0, 40)) + "'");
    if (section == "$Entities") {
      std::uint64_t counts[4];
      for (std::uint64_t& count : counts) count = source.count("entity count");
      for (int dimension = 0; dimension < 4; ++dimension) {
        for (std::uint64_t e = 0; e < counts[dimension]; ++e) {
          const std::int64_t tag = source.tag("entity tag");
          const int coordinates = dimension == 0 ? 3 : 6;  // points: x y z; others: bounding box
          for (int i = 0; i < coordinates; ++i) source.real("entity coordinate");
          const std::uint64_t physical_count = source.count("physical tag count");
          std::int32_t label = static_cast<std::int32_t>(tag);
          for (std::uint64_t p = 0; p < physical_count; ++p) {
            const std::int64_t physical = source.tag("physical tag");
            if (p == 0) label = static_cast<std::int32_t>(physical);
          }
          if (dimension > 0) {
            const std::uint64_t bounding = source.count("bounding entity count");
            for (std::uint64_t b = 0; b < bounding; ++b) source.tag("bounding entity tag");
          }
          entity_labels[{dimension, tag}] = label;
        }
      }
      source.expect_end(section);
    } else if (section == "$Nodes") {
      const std::uint64_t blocks = source.count("node block count");
      const std::uint64_t count = source.count("node count");
      const std::int64_t min_tag = source.wide_tag("minimum node tag");
      const std::int64_t max_tag = source.wide_tag("maximum node tag");
      nodes.reserve(min_tag, max_tag, count);
      mesh.points.reserve(count);
      std::vector<std::int64_t> tags;
      for (std::uint64_t b = 0; b < blocks; ++b) {
        const std::int64_t dimension = source.tag("entity dimension");
        source.tag("entity tag");
        const std::int64_t parametric = source.tag("parametric flag");
        const std::uint64_t block_count = source.count("nodes in block");
        tags.resize(block_count);
        for (std::int64_t& tag : tags) tag = source.wide_tag("node tag");
        for (const std::int64_t tag : tags) {
          Vector3 p;
          p.x = source.real("node x");
          p.y = source.real("node y");
          p.z = source.real("node z");
          if (parametric != 0) {
            for (std::int64_t i = 0; i < dimension; ++i) source.real("node parametric coordinate");
          }
          if (nodes.find(tag) != NodeTable::kMissing) source.error("node " + std::to_string(tag) + " defined twice");
          nodes.add(tag, static_cast<std::uint32_t>(mesh.points.size()));
          mesh.points.push_back(p);
        }
      }
      source.expect_end(section);
      seen_nodes = true;
    } else if (section == "$Elements") {
      if (!seen_nodes) source.error("$Elements before $Nodes");
      const std::uint64_t blocks = source.count("element block count");
      source.count("element count");
      source.wide_tag("minimum element tag");
      source.wide_tag("maximum element tag");
      for (std::uint64_t b = 0; b < blocks; ++b) {
        const std::int64_t dimension = source.tag("entity dimension");
        const std::int64_t entity = source.tag("entity tag");
        const std::int64_t type = source.tag("element type");
        const std::uint64_t block_count = source.count("elements in block");
        const auto found = entity_labels.find({static_cast<int>(dimension), entity});
        const std::int32_t label = found != entity_labels.end() ? found->second : static_cast<std::int32_t>(entity);
        if (type != kGmshTriangle && type != kGmshTetrahedron) {
          source.skip_elements(type, block_count);
          continue;
        }
        const int corners = type == kGmshTriangle ? 3 : 4;
        for (std::uint64_t e = 0; e < block_count; ++e) {
          const std::int64_t element_tag = source.wide_tag("element tag");
          std::array<std::uint32_t, 4> vertices{};
          for (int i = 0; i < corners; ++i) {
            const std::int64_t node = source.wide_tag("element node tag");
            const std::uint32_t index = nodes.find(node);
            if (index == NodeTable::kMissing) {
              source.error("element " + std::to_string(element_tag) + " references node " + std::to_string(node) +
                           ", which is not in $Nodes");
            }
            vertices[i] = index;
          }
          if (type == kGmshTriangle) {
            mesh.boundary_triangles.push_back({vertices[0], vertices[1], vertices[2]});
            mesh.boundary_labels.push_back(label);
          } else {
            mesh.tetrahedra.push_back(vertices);
            mesh.region_labels.push_back(label);
          }
        }
      }
      source.expect_end(section);
      seen_elements = true;
    } else {
      source.skip_section(section);  // $PhysicalNames, $NodeData, $Periodic, ...
    }
  }
  if (!seen_elements) fail(path, "no $Elements section");
  return mesh;
}

}  // namespace

TetMesh read_gmsh(const std::filesystem::path& path) {
  const std::string bytes = read_whole_file(path);
  TextScanner scanner(bytes, path);
  // $MeshFormat comes first (the format's rule): its file type says how the rest is read.
  if (scanner.next_token() != "$MeshFormat") fail(path, "not a Gmsh file: no $MeshFormat section first");
  const std::string_view version = scanner.next_token();
  if (version.substr(0, 3) != "4.1") scanner.fail_at_line("MSH version " + std::string(version) + " is not supported; only MSH 4.1 is");
  const std::int64_t file_type = scanner.next_integer("file type");
  const std::int64_t data_size = scanner.next_integer("data size");
  if (file_type == 1) {
    if (data_size != 8) scanner.fail_at_line("binary MSH with a data size of " + std::to_string(data_size) + " is not supported (8 is)");
    // Past the two text lines the scanner read ("$MeshFormat", then the format line), the mark.
    BinarySource source(bytes, bytes.find("$MeshFormat"), path);
    source.section();
    source.section();
    source.read_byte_order_mark();
    source.expect_end("$MeshFormat");
    return read_sections(source, path);
  }
  if (file_type != 0) scanner.fail_at_line("MSH file type " + std::to_string(file_type) + " is neither ASCII (0) nor binary (1)");
  TextSource source(scanner, path);
  source.expect_end("$MeshFormat");
  return read_sections(source, path);
}

namespace {

struct GmshGroup {
  std::int32_t label;           // the TetMesh label
  std::int32_t physical_tag;    // > 0
  std::int32_t entity_tag;      // 1, 2, ...
  std::string name;
  std::vector<std::size_t> elements;
  Vector3 box_min{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  Vector3 box_max{-std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(), -std::numeric_limits<double>::max()};
};

// One group per distinct label, in increasing label order; Gmsh needs positive physical tags,
// so labels <= 0 take fresh tags above the largest label.
std::vector<GmshGroup> make_groups(const std::vector<std::int32_t>& labels, const std::map<std::int32_t, std::string>& names,
                                   const char* default_prefix) {
  std::map<std::int32_t, std::size_t> group_of_label;
  for (std::int32_t label : labels) group_of_label.emplace(label, 0);
  std::vector<GmshGroup> groups;
  std::int32_t next_fresh = 1;
  for (const auto& [label, ignored] : group_of_label) next_fresh = std::max(next_fresh, label + 1);
  for (auto& [label, index] : group_of_label) {
    index = groups.size();
    GmshGroup group;
    group.label = label;
    group.physical_tag = label > 0 ? label : next_fresh++;
    group.entity_tag = static_cast<std::int32_t>(groups.size() + 1);
    const auto named = names.find(label);
    group.name = named != names.end() ? named->second : default_prefix + std::to_string(label);
    std::replace(group.name.begin(), group.name.end(), '"', '\'');
    groups.push_back(std::move(group));
  }
  for (std::size_t e = 0; e < labels.size(); ++e) groups[group_of_label[labels[e]]].elements.push_back(e);
  return groups;
}

template <std::size_t N>
void grow_boxes(std::vector<GmshGroup>& groups, const std::vector<std::array<std::uint32_t, N>>& elements,
                const std::vector<Vector3>& points) {
  for (GmshGroup& group : groups) {
    for (std::size_t e : group.elements) {
      for (std::uint32_t v : elements[e]) {
        group.box_min = component_min(group.box_min, points[v]);
        group.box_max = component_max(group.box_max, points[v]);
      }
    }
  }
}

void append_entity_line(std::string& out, const GmshGroup& group) {
  append_integer(out, group.entity_tag);
  for (const Vector3* corner : {&group.box_min, &group.box_max}) {
    for (int axis = 0; axis < 3; ++axis) {
      out += ' ';
      append_number(out, (*corner)[axis]);
    }
  }
  out += " 1 ";
  append_integer(out, group.physical_tag);
  out += " 0\n";  // no bounding entities: the mesh needs none to be read
}

}  // namespace

void write_gmsh(const TetMesh& mesh, const std::filesystem::path& path, const VolumeWriteOptions& options) {
  std::vector<GmshGroup> volumes = make_groups(mesh.region_labels, options.region_names, "region_");
  std::vector<GmshGroup> surfaces = make_groups(mesh.boundary_labels, options.face_names, "face_");
  grow_boxes(volumes, mesh.tetrahedra, mesh.points);
  grow_boxes(surfaces, mesh.boundary_triangles, mesh.points);

  std::string out;
  out.reserve(1024 + mesh.points.size() * 64 + mesh.tetrahedra.size() * 48 + mesh.boundary_triangles.size() * 40);
  out += "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PhysicalNames\n";
  append_integer(out, static_cast<std::int64_t>(volumes.size() + surfaces.size()));
  out += '\n';
  for (const auto& [dimension, groups] : {std::pair{2, &surfaces}, std::pair{3, &volumes}}) {
    for (const GmshGroup& group : *groups) {
      append_integer(out, dimension);
      out += ' ';
      append_integer(out, group.physical_tag);
      out += " \"" + group.name + "\"\n";
    }
  }
  out += "$EndPhysicalNames\n$Entities\n0 0 ";
  append_integer(out, static_cast<std::int64_t>(surfaces.size()));
  out += ' ';
  append_integer(out, static_cast<std::int64_t>(volumes.size()));
  out += '\n';
  for (const GmshGroup& group : surfaces) append_entity_line(out, group);
  for (const GmshGroup& group : volumes) append_entity_line(out, group);
  out += "$EndEntities\n$Nodes\n";

  // All nodes in one block on the first volume (or, without tetrahedra, surface) entity.
  const std::size_t node_count = mesh.points.size();
  out += "1 ";
  append_integer(out, static_cast<std::int64_t>(node_count));
  out += " 1 ";
  append_integer(out, static_cast<std::int64_t>(node_count));
  out += volumes.empty() ? "\n2 1 0 " : "\n3 1 0 ";
  append_integer(out, static_cast<std::int64_t>(node_count));
  out += '\n';
  for (std::size_t v = 0; v < node_count; ++v) {
    append_integer(out, static_cast<std::int64_t>(v) + 1);
    out += '\n';
  }
  for (const Vector3& p : mesh.points) {
    append_point(out, p);
    out += '\n';
  }
  out += "$EndNodes\n$Elements\n";
  const std::size_t element_count = mesh.boundary_triangles.size() + mesh.tetrahedra.size();
  append_integer(out, static_cast<std::int64_t>(surfaces.size() + volumes.size()));
  out += ' ';
  append_integer(out, static_cast<std::int64_t>(element_count));
  out += " 1 ";
  append_integer(out, static_cast<std::int64_t>(element_count));
  out += '\n';
  std::int64_t element_tag = 1;
  const auto append_blocks = [&](const std::vector<GmshGroup>& groups, int dimension, int type, const auto& elements) {
    for (const GmshGroup& group : groups) {
      append_integer(out, dimension);
      out += ' ';
      append_integer(out, group.entity_tag);
      out += ' ';
      append_integer(out, type);
      out += ' ';
      append_integer(out, static_cast<std::int64_t>(group.elements.size()));
      out += '\n';
      for (std::size_t e : group.elements) {
        append_integer(out, element_tag++);
        for (std::uint32_t v : elements[e]) {
          out += ' ';
          append_integer(out, static_cast<std::int64_t>(v) + 1);
        }
        out += '\n';
      }
    }
  };
  append_blocks(surfaces, 2, kGmshTriangle, mesh.boundary_triangles);
  append_blocks(volumes, 3, kGmshTetrahedron, mesh.tetrahedra);
  out += "$EndElements\n";
  write_whole_file(path, out);
}

}  // namespace anatomesh::mesh_io_detail
