// Gmsh MSH 4.1 ASCII: writing tetrahedra and boundary triangles as physical volumes and
// surfaces, and reading triangles (type 2) and tetrahedra (type 4) from any 4.1 ASCII file.
#include <algorithm>
#include <cstdint>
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

// Skips to the line "$End<name>".
void skip_section(TextScanner& scanner, std::string_view name, const std::filesystem::path& path) {
  const std::string end = "$End" + std::string(name.substr(1));
  std::string_view line;
  while (scanner.next_line(line)) {
    if (line == end) return;
  }
  fail(path, "section " + std::string(name) + " has no " + end);
}

void expect_end(TextScanner& scanner, std::string_view name) {
  const std::string end = "$End" + std::string(name.substr(1));
  const std::string_view token = scanner.next_token();
  if (token != end) scanner.fail_at_line("expected " + end + ", found '" + std::string(token.substr(0, 40)) + "'");
}

std::size_t read_count(TextScanner& scanner, const char* what) {
  const std::int64_t count = scanner.next_integer(what);
  if (count < 0) scanner.fail_at_line(std::string("negative ") + what);
  return static_cast<std::size_t>(count);
}

}  // namespace

TetMesh read_gmsh(const std::filesystem::path& path) {
  const std::string bytes = read_whole_file(path);
  TextScanner scanner(bytes, path);
  TetMesh mesh;
  // (dimension, entity tag) -> label: the entity's first physical tag, else its own tag.
  std::map<std::pair<int, std::int64_t>, std::int32_t> entity_labels;
  NodeTable nodes;
  bool seen_format = false;
  bool seen_nodes = false;
  bool seen_elements = false;
  for (std::string_view section = scanner.next_token(); !section.empty(); section = scanner.next_token()) {
    if (section.front() != '$') scanner.fail_at_line("expected a $Section, found '" + std::string(section.substr(0, 40)) + "'");
    if (section == "$MeshFormat") {
      const std::string_view version = scanner.next_token();
      if (version.substr(0, 3) != "4.1") {
        scanner.fail_at_line("MSH version " + std::string(version) + " is not supported; only MSH 4.1 is");
      }
      const std::int64_t file_type = scanner.next_integer("file type");
      if (file_type != 0) scanner.fail_at_line("binary MSH is not supported; save as ASCII");
      scanner.next_integer("data size");
      expect_end(scanner, section);
      seen_format = true;
    } else if (section == "$Entities") {
      std::size_t counts[4];
      for (std::size_t& count : counts) count = read_count(scanner, "entity count");
      for (int dimension = 0; dimension < 4; ++dimension) {
        for (std::size_t e = 0; e < counts[dimension]; ++e) {
          const std::int64_t tag = scanner.next_integer("entity tag");
          const int coordinates = dimension == 0 ? 3 : 6;  // points: x y z; others: bounding box
          for (int i = 0; i < coordinates; ++i) scanner.next_double("entity coordinate");
          const std::size_t physical_count = read_count(scanner, "physical tag count");
          std::int32_t label = static_cast<std::int32_t>(tag);
          for (std::size_t p = 0; p < physical_count; ++p) {
            const std::int64_t physical = scanner.next_integer("physical tag");
            if (p == 0) label = static_cast<std::int32_t>(physical);
          }
          if (dimension > 0) {
            const std::size_t bounding = read_count(scanner, "bounding entity count");
            for (std::size_t b = 0; b < bounding; ++b) scanner.next_integer("bounding entity tag");
          }
          entity_labels[{dimension, tag}] = label;
        }
      }
      expect_end(scanner, section);
    } else if (section == "$Nodes") {
      const std::size_t blocks = read_count(scanner, "node block count");
      const std::size_t count = read_count(scanner, "node count");
      const std::int64_t min_tag = scanner.next_integer("minimum node tag");
      const std::int64_t max_tag = scanner.next_integer("maximum node tag");
      nodes.reserve(min_tag, max_tag, count);
      mesh.points.reserve(count);
      std::vector<std::int64_t> tags;
      for (std::size_t b = 0; b < blocks; ++b) {
        const std::int64_t dimension = scanner.next_integer("entity dimension");
        scanner.next_integer("entity tag");
        const std::int64_t parametric = scanner.next_integer("parametric flag");
        const std::size_t block_count = read_count(scanner, "nodes in block");
        tags.resize(block_count);
        for (std::int64_t& tag : tags) tag = scanner.next_integer("node tag");
        for (std::int64_t tag : tags) {
          Vector3 p;
          p.x = scanner.next_double("node x");
          p.y = scanner.next_double("node y");
          p.z = scanner.next_double("node z");
          if (parametric != 0) {
            for (std::int64_t i = 0; i < dimension; ++i) scanner.next_double("node parametric coordinate");
          }
          if (nodes.find(tag) != NodeTable::kMissing) scanner.fail_at_line("node " + std::to_string(tag) + " defined twice");
          nodes.add(tag, static_cast<std::uint32_t>(mesh.points.size()));
          mesh.points.push_back(p);
        }
      }
      expect_end(scanner, section);
      seen_nodes = true;
    } else if (section == "$Elements") {
      if (!seen_nodes) scanner.fail_at_line("$Elements before $Nodes");
      const std::size_t blocks = read_count(scanner, "element block count");
      read_count(scanner, "element count");
      scanner.next_integer("minimum element tag");
      scanner.next_integer("maximum element tag");
      for (std::size_t b = 0; b < blocks; ++b) {
        const std::int64_t dimension = scanner.next_integer("entity dimension");
        const std::int64_t entity = scanner.next_integer("entity tag");
        const std::int64_t type = scanner.next_integer("element type");
        const std::size_t block_count = read_count(scanner, "elements in block");
        const auto found = entity_labels.find({static_cast<int>(dimension), entity});
        const std::int32_t label = found != entity_labels.end() ? found->second : static_cast<std::int32_t>(entity);
        if (type != kGmshTriangle && type != kGmshTetrahedron) {
          // Gmsh writes one element per line, so other types (and their node counts) are skipped by line.
          std::string_view line;
          for (std::size_t e = 0; e < block_count; ++e) {
            if (!scanner.next_line(line)) fail(path, "file ends inside $Elements");
          }
          continue;
        }
        const int corners = type == kGmshTriangle ? 3 : 4;
        for (std::size_t e = 0; e < block_count; ++e) {
          const std::int64_t element_tag = scanner.next_integer("element tag");
          std::array<std::uint32_t, 4> vertices{};
          for (int i = 0; i < corners; ++i) {
            const std::int64_t node = scanner.next_integer("element node tag");
            const std::uint32_t index = nodes.find(node);
            if (index == NodeTable::kMissing) {
              scanner.fail_at_line("element " + std::to_string(element_tag) + " references node " + std::to_string(node) +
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
      expect_end(scanner, section);
      seen_elements = true;
    } else {
      skip_section(scanner, section, path);  // $PhysicalNames, $NodeData, $Periodic, ...
    }
  }
  if (!seen_format) fail(path, "not a Gmsh file: no $MeshFormat section");
  if (!seen_elements) fail(path, "no $Elements section");
  return mesh;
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
