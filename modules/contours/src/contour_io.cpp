// Reading slice contours from the text format and from VTP polylines, and the checks that make a stack joinable.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <vtkCellArray.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include "anatomesh/contours/contours.h"
#include "anatomesh/core/error.h"

namespace anatomesh {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> split_words(const std::string& line) {
  std::vector<std::string> words;
  std::istringstream stream(line);
  std::string word;
  while (stream >> word) words.push_back(word);
  return words;
}

double parse_coordinate(const std::string& word, const std::string& where) {
  double value = 0.0;
  const char* begin = word.data();
  const char* end = word.data() + word.size();
  if (*begin == '+') ++begin;  // from_chars does not take a leading plus
  const auto result = std::from_chars(begin, end, value);
  if (result.ec != std::errc() || result.ptr != end || !std::isfinite(value)) {
    throw Error(where + ": expected a number, got '" + word + "'");
  }
  return value;
}

double cross(const ContourPoint& o, const ContourPoint& a, const ContourPoint& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Proper or touching intersection of segments ab and cd (collinear overlaps included).
bool segments_meet(const ContourPoint& a, const ContourPoint& b, const ContourPoint& c, const ContourPoint& d) {
  const double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  const auto on_segment = [](const ContourPoint& p, const ContourPoint& q, const ContourPoint& r) {
    return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y && r.y <= std::max(p.y, q.y);
  };
  return (d1 == 0 && on_segment(c, d, a)) || (d2 == 0 && on_segment(c, d, b)) || (d3 == 0 && on_segment(a, b, c)) ||
         (d4 == 0 && on_segment(a, b, d));
}

struct Segment {
  std::size_t contour, index;
  ContourPoint a, b;
  double min_x, max_x, min_y, max_y;
};

// Every pair of segments of one slice, except neighbours along one contour, must be disjoint.
// A sweep over x keeps it near-linear for the contours met in practice.
void check_crossings(const ContourSlice& slice) {
  std::vector<Segment> segments;
  for (std::size_t c = 0; c < slice.contours.size(); ++c) {
    const auto& points = slice.contours[c].points;
    for (std::size_t n = 0; n < points.size(); ++n) {
      const ContourPoint& a = points[n];
      const ContourPoint& b = points[(n + 1) % points.size()];
      segments.push_back({c, n, a, b, std::min(a.x, b.x), std::max(a.x, b.x), std::min(a.y, b.y), std::max(a.y, b.y)});
    }
  }
  std::sort(segments.begin(), segments.end(), [](const Segment& s, const Segment& t) { return s.min_x < t.min_x; });
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const Segment& s = segments[i];
    for (std::size_t j = i + 1; j < segments.size() && segments[j].min_x <= s.max_x; ++j) {
      const Segment& t = segments[j];
      if (t.max_y < s.min_y || t.min_y > s.max_y) continue;
      if (s.contour == t.contour) {
        const std::size_t count = slice.contours[s.contour].points.size();
        if ((s.index + 1) % count == t.index || (t.index + 1) % count == s.index) continue;  // they share a point
      }
      if (!segments_meet(s.a, s.b, t.a, t.b)) continue;
      const Contour& first = slice.contours[s.contour];
      const Contour& second = slice.contours[t.contour];
      if (s.contour == t.contour) {
        throw Error(first.where + ": the contour crosses itself (its segments " + std::to_string(std::min(s.index, t.index) + 1) +
                    " and " + std::to_string(std::max(s.index, t.index) + 1) + " meet)");
      }
      throw Error(first.where + ": the contour crosses the contour at " + second.where + " in the same slice");
    }
  }
}

}  // namespace

ContourStack parse_contour_text(const std::string& text, const std::string& name) {
  ContourStack stack;
  std::istringstream stream(text);
  std::string line;
  std::size_t line_number = 0;
  bool in_contour = false;
  while (std::getline(stream, line)) {
    ++line_number;
    const std::string where = name + ":" + std::to_string(line_number);
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    const std::vector<std::string> words = split_words(line);
    if (words.empty()) continue;
    if (words[0] == "slice") {
      if (words.size() != 2) throw Error(where + ": expected 'slice Z' (one number, the plane's z in mm)");
      stack.slices.push_back({parse_coordinate(words[1], where), {}, where});
      in_contour = false;
    } else if (words[0] == "contour") {
      if (words.size() != 1) throw Error(where + ": 'contour' takes no values; its points follow, one 'x y' per line");
      if (stack.slices.empty()) throw Error(where + ": 'contour' before any 'slice Z' line");
      stack.slices.back().contours.push_back({{}, where});
      in_contour = true;
    } else {
      if (!std::isdigit(static_cast<unsigned char>(words[0][0])) && words[0][0] != '-' && words[0][0] != '+' && words[0][0] != '.') {
        throw Error(where + ": unknown keyword '" + words[0] + "' (expected 'slice', 'contour' or an 'x y' point)");
      }
      if (!in_contour) throw Error(where + ": a point before any 'contour' line");
      if (words.size() != 2) throw Error(where + ": expected a point 'x y' (two numbers), got " + std::to_string(words.size()) + " values");
      stack.slices.back().contours.back().points.push_back({parse_coordinate(words[0], where), parse_coordinate(words[1], where)});
    }
  }
  if (stack.slices.empty()) throw Error(name + ": no 'slice' line; the file holds no contours");
  validate_contours(stack);
  return stack;
}

namespace {

ContourStack read_vtp_contours(const fs::path& path) {
  const std::string name = path.string();
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(name.c_str());
  if (!reader->CanReadFile(name.c_str())) throw Error(name + ": not a VTK XML PolyData file");
  reader->Update();
  vtkPolyData* polydata = reader->GetOutput();
  if (!polydata || reader->GetErrorCode() != 0) throw Error(name + ": cannot read the VTP file");
  vtkPoints* points = polydata->GetPoints();
  if (!points || points->GetNumberOfPoints() == 0) throw Error(name + ": the file holds no points");
  double bounds[6];
  points->GetBounds(bounds);
  const double diagonal = std::hypot(bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4]);
  const double tolerance = 1e-6 * std::max(diagonal, 1e-9);

  std::vector<std::pair<double, Contour>> contours;
  std::size_t cell_index = 0;
  const auto add_cells = [&](vtkCellArray* cells, bool polygons) {
    if (!cells) return;
    vtkNew<vtkIdList> ids;
    for (cells->InitTraversal(); cells->GetNextCell(ids);) {
      ++cell_index;
      const std::string where = name + ": " + (polygons ? "polygon " : "polyline ") + std::to_string(cell_index);
      const vtkIdType count = ids->GetNumberOfIds();
      if (count < 2) throw Error(where + ": has " + std::to_string(count) + " point(s); a closed contour needs at least 3");
      double first[3], last[3];
      points->GetPoint(ids->GetId(0), first);
      points->GetPoint(ids->GetId(count - 1), last);
      const double gap = std::hypot(first[0] - last[0], first[1] - last[1], first[2] - last[2]);
      const bool repeats_first = ids->GetId(0) == ids->GetId(count - 1) || gap <= tolerance;
      if (!polygons && !repeats_first) {
        throw Error(where + ": the polyline is not closed (its first and last points are " + std::to_string(gap) +
                    " mm apart); a contour must end where it starts");
      }
      Contour contour{{}, where};
      double z_low = first[2], z_high = first[2];
      const vtkIdType used = repeats_first ? count - 1 : count;
      for (vtkIdType n = 0; n < used; ++n) {
        double p[3];
        points->GetPoint(ids->GetId(n), p);
        z_low = std::min(z_low, p[2]);
        z_high = std::max(z_high, p[2]);
        contour.points.push_back({p[0], p[1]});
      }
      if (z_high - z_low > tolerance) {
        throw Error(where + ": not in one plane z = const (z from " + std::to_string(z_low) + " to " + std::to_string(z_high) +
                    " mm); contours lie in slices parallel to the xy plane");
      }
      contours.emplace_back(0.5 * (z_low + z_high), std::move(contour));
    }
  };
  add_cells(polydata->GetLines(), false);
  add_cells(polydata->GetPolys(), true);
  if (contours.empty()) throw Error(name + ": the file holds no line or polygon cells (contours)");

  // Slices by z, contours within the tolerance of one another joining one slice.
  std::stable_sort(contours.begin(), contours.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  ContourStack stack;
  for (auto& [z, contour] : contours) {
    if (stack.slices.empty() || z - stack.slices.back().z > tolerance) {
      stack.slices.push_back({z, {}, name + ": slice z = " + std::to_string(z)});
    }
    stack.slices.back().contours.push_back(std::move(contour));
  }
  validate_contours(stack);
  return stack;
}

}  // namespace

ContourStack read_contours(const fs::path& path) {
  std::error_code error;
  if (!fs::is_regular_file(path, error)) throw Error(path.string() + ": contour file not found");
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".vtp") return read_vtp_contours(path);
  std::ifstream stream(path, std::ios::binary);
  std::ostringstream text;
  text << stream.rdbuf();
  if (!stream) throw Error(path.string() + ": cannot read the contour file");
  return parse_contour_text(text.str(), path.string());
}

void validate_contours(ContourStack& stack) {
  for (ContourSlice& slice : stack.slices) {
    if (slice.contours.empty()) {
      throw Error(slice.where + ": the slice has no contour; leave out slices where the object is absent (the ends are capped)");
    }
    const Contour* without_area = nullptr;
    for (Contour& contour : slice.contours) {
      auto& points = contour.points;
      // Consecutive repeats (and a last point repeating the first) carry no shape.
      points.erase(std::unique(points.begin(), points.end(),
                               [](const ContourPoint& a, const ContourPoint& b) { return a.x == b.x && a.y == b.y; }),
                   points.end());
      while (points.size() > 1 && points.front().x == points.back().x && points.front().y == points.back().y) points.pop_back();
      if (points.size() < 3) {
        throw Error(contour.where + ": the contour has " + std::to_string(points.size()) +
                    " distinct point(s); a closed contour needs at least 3");
      }
      double area = 0.0, extent = 0.0;
      for (std::size_t n = 0; n < points.size(); ++n) {
        const ContourPoint& a = points[n];
        const ContourPoint& b = points[(n + 1) % points.size()];
        area += a.x * b.y - b.x * a.y;
        extent = std::max({extent, std::abs(b.x - points[0].x), std::abs(b.y - points[0].y)});
      }
      // Relative to the contour's own size, so that micrometre-scale contours are not refused.
      if (std::abs(0.5 * area) <= 1e-9 * extent * extent && without_area == nullptr) without_area = &contour;
    }
    // Crossings first: a figure eight encloses no signed area either, and "collinear" misled.
    check_crossings(slice);
    if (without_area != nullptr) throw Error(without_area->where + ": the contour encloses no area (its points are collinear)");
  }
  std::stable_sort(stack.slices.begin(), stack.slices.end(), [](const ContourSlice& a, const ContourSlice& b) { return a.z < b.z; });
  for (std::size_t s = 1; s < stack.slices.size(); ++s) {
    if (stack.slices[s].z == stack.slices[s - 1].z) {
      throw Error(stack.slices[s].where + ": a second slice at z = " + std::to_string(stack.slices[s].z) + " (the first is at " +
                  stack.slices[s - 1].where + "); put all contours of a plane under one 'slice' line");
    }
  }
  if (stack.slices.size() < 2) {
    throw Error((stack.slices.empty() ? std::string("contours") : stack.slices[0].where) +
                ": a contour stack needs at least two slices to be joined into a surface, found " +
                std::to_string(stack.slices.size()));
  }
}

}  // namespace anatomesh
