// The only translation unit that sees VTK: polydata (.vtp; legacy .vtk writing, its reading is
// legacy_vtk_io.cpp's) and unstructured grid
// (.vtu) reading and writing, converted at from_vtk_polydata / to_vtk_polydata and friends.
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkIdList.h>
#include <vtkIntArray.h>
#include <vtkLogger.h>
#include <vtkOutputWindow.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkDataWriter.h>
#include <vtkPolyDataWriter.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cmath>
#include <fstream>
#include <mutex>

#include "formats.h"
#include "text_io.h"

namespace anatomesh::mesh_io_detail {
namespace {

// Routes VTK's messages into strings while one of our VTK calls runs: VTK reports problems
// (from its parsers and executives, not only the reader we hold) both to vtkLogger, which
// prints to stderr, and to vtkOutputWindow, and the library never prints.  For the duration
// of one call vtkLogger's stderr output is turned off and a capturing window is swapped in,
// then both are restored; a mutex keeps our own VTK calls from overlapping the swap.
class CapturingOutputWindow : public vtkOutputWindow {
 public:
  static CapturingOutputWindow* New() { return new CapturingOutputWindow; }
  void DisplayText(const char* text) override { keep(warnings, text); }
  void DisplayErrorText(const char* text) override { keep(errors, text); }
  void DisplayWarningText(const char* text) override { keep(warnings, text); }
  void DisplayGenericWarningText(const char* text) override { keep(warnings, text); }
  void DisplayDebugText(const char*) override {}
  std::string errors;    // the first error, cleaned
  std::string warnings;  // the first warning, cleaned

 private:
  // "ERROR: In file.cxx, line 521\nvtkXMLPolyDataReader (0x...): Error parsing ...\n\n" ->
  // "Error parsing ...": the source location and object address mean nothing to a user.
  static void keep(std::string& slot, const char* text) {
    if (!slot.empty() || text == nullptr) return;
    std::string message = text;
    if (message.rfind("ERROR: In ", 0) == 0 || message.rfind("Warning: In ", 0) == 0 ||
        message.rfind("Generic Warning: In ", 0) == 0) {
      const std::size_t newline = message.find('\n');
      message = newline == std::string::npos ? std::string() : message.substr(newline + 1);
    }
    const std::size_t object_end = message.find("): ");
    if (object_end != std::string::npos && message.find(" (0x") < object_end) message = message.substr(object_end + 3);
    while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
    slot = message;
  }
};

class ScopedVtkMessages {
 public:
  ScopedVtkMessages()
      : lock_(mutex()), previous_(vtkOutputWindow::GetInstance()), previous_verbosity_(vtkLogger::GetCurrentVerbosityCutoff()) {
    window_ = vtkSmartPointer<CapturingOutputWindow>::New();
    vtkOutputWindow::SetInstance(window_);
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  }
  ~ScopedVtkMessages() {
    vtkLogger::SetStderrVerbosity(previous_verbosity_);
    vtkOutputWindow::SetInstance(previous_);
  }
  ScopedVtkMessages(const ScopedVtkMessages&) = delete;
  ScopedVtkMessages& operator=(const ScopedVtkMessages&) = delete;
  const std::string& errors() const { return window_->errors; }
  const std::string& warnings() const { return window_->warnings; }

 private:
  static std::mutex& mutex() {
    static std::mutex instance;
    return instance;
  }
  std::lock_guard<std::mutex> lock_;
  vtkSmartPointer<vtkOutputWindow> previous_;  // holds a reference so SetInstance does not free it
  vtkLogger::Verbosity previous_verbosity_;
  vtkSmartPointer<CapturingOutputWindow> window_;
};

void require_file(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) fail(path, "file not found");
}

// The first bytes, to tell XML from legacy VTK before VTK's readers guess.
std::string file_head(const std::filesystem::path& path, std::size_t count) {
  std::ifstream stream(path, std::ios::binary);
  std::string head(count, '\0');
  stream.read(head.data(), static_cast<std::streamsize>(count));
  head.resize(static_cast<std::size_t>(stream.gcount()));
  return head;
}

std::int32_t to_label(double value) { return static_cast<std::int32_t>(std::lround(value)); }

vtkSmartPointer<vtkPoints> to_vtk_points(const std::vector<Vector3>& positions) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(positions.size()));
  for (std::size_t v = 0; v < positions.size(); ++v) {
    points->SetPoint(static_cast<vtkIdType>(v), positions[v].x, positions[v].y, positions[v].z);
  }
  return points;
}

std::vector<Vector3> from_vtk_points(vtkPoints* points) {
  std::vector<Vector3> positions;
  if (points == nullptr) return positions;
  positions.resize(static_cast<std::size_t>(points->GetNumberOfPoints()));
  double p[3];
  for (std::size_t v = 0; v < positions.size(); ++v) {
    points->GetPoint(static_cast<vtkIdType>(v), p);
    positions[v] = {p[0], p[1], p[2]};
  }
  return positions;
}

vtkSmartPointer<vtkIntArray> int_array(const char* name, const std::vector<std::int32_t>& values) {
  auto array = vtkSmartPointer<vtkIntArray>::New();
  array->SetName(name);
  array->SetNumberOfComponents(1);
  array->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i) array->SetValue(static_cast<vtkIdType>(i), values[i]);
  return array;
}

// The label column of a polydata: the named cell array, or the first conventional one present.
vtkDataArray* find_label_array(vtkPolyData* polydata, const std::string& requested, const std::filesystem::path& path) {
  vtkCellData* cell_data = polydata->GetCellData();
  if (!requested.empty()) {
    vtkDataArray* array = cell_data->GetArray(requested.c_str());
    if (array == nullptr) {
      std::string present;
      for (int i = 0; i < cell_data->GetNumberOfArrays(); ++i) {
        if (const char* name = cell_data->GetArrayName(i)) present += std::string(present.empty() ? "" : ", ") + name;
      }
      fail(path, "no numeric cell array '" + requested + "' (cell arrays: " + (present.empty() ? "none" : present) + ")");
    }
    return array;
  }
  for (const char* name : {"ModelFaceID", "CellEntityIds", "label", "labels", "RegionId"}) {
    if (vtkDataArray* array = cell_data->GetArray(name)) return array;
  }
  return nullptr;
}

TriangleSoup from_vtk_polydata(vtkPolyData* polydata, const std::string& label_array, const std::filesystem::path& path) {
  TriangleSoup soup;
  soup.positions = from_vtk_points(polydata->GetPoints());
  vtkDataArray* labels = find_label_array(polydata, label_array, path);
  if (labels != nullptr && labels->GetNumberOfTuples() != polydata->GetNumberOfCells()) {
    fail(path, std::string("cell array '") + labels->GetName() + "' has " + std::to_string(labels->GetNumberOfTuples()) +
                   " values for " + std::to_string(polydata->GetNumberOfCells()) + " cells");
  }
  const auto label_of = [labels](vtkIdType cell) { return labels != nullptr ? to_label(labels->GetComponent(cell, 0)) : 0; };
  // Cell ids run over verts, lines, polys, strips in that order.
  vtkIdType cell = polydata->GetNumberOfVerts() + polydata->GetNumberOfLines();
  vtkIdType count = 0;
  const vtkIdType* ids = nullptr;
  vtkCellArray* polys = polydata->GetPolys();
  polys->InitTraversal();
  while (polys->GetNextCell(count, ids)) {
    if (count < 3) fail(path, "polygon " + std::to_string(cell) + " has " + std::to_string(count) + " points");
    const std::int32_t label = label_of(cell);
    for (vtkIdType k = 1; k + 1 < count; ++k) {
      soup.triangles.push_back({static_cast<std::uint32_t>(ids[0]), static_cast<std::uint32_t>(ids[k]),
                                static_cast<std::uint32_t>(ids[k + 1])});
      soup.labels.push_back(label);
    }
    ++cell;
  }
  vtkCellArray* strips = polydata->GetStrips();
  strips->InitTraversal();
  while (strips->GetNextCell(count, ids)) {
    const std::int32_t label = label_of(cell);
    for (vtkIdType k = 0; k + 2 < count; ++k) {
      // Every other triangle of a strip is listed clockwise: swap to keep one orientation.
      const auto a = static_cast<std::uint32_t>(ids[k]);
      const auto b = static_cast<std::uint32_t>(ids[k + 1]);
      const auto c = static_cast<std::uint32_t>(ids[k + 2]);
      soup.triangles.push_back(k % 2 == 0 ? TriangleVertices{a, b, c} : TriangleVertices{b, a, c});
      soup.labels.push_back(label);
    }
    ++cell;
  }
  return soup;
}

vtkSmartPointer<vtkPolyData> to_vtk_polydata(const TriangleSoup& soup) {
  auto polydata = vtkSmartPointer<vtkPolyData>::New();
  polydata->SetPoints(to_vtk_points(soup.positions));
  auto polys = vtkSmartPointer<vtkCellArray>::New();
  polys->AllocateExact(static_cast<vtkIdType>(soup.triangles.size()), static_cast<vtkIdType>(3 * soup.triangles.size()));
  for (const TriangleVertices& triangle : soup.triangles) {
    const vtkIdType ids[3] = {triangle[0], triangle[1], triangle[2]};
    polys->InsertNextCell(3, ids);
  }
  polydata->SetPolys(polys);
  std::vector<std::int32_t> labels = soup.labels;
  labels.resize(soup.triangles.size(), 0);
  polydata->GetCellData()->AddArray(int_array("label", labels));
  polydata->GetCellData()->AddArray(int_array("ModelFaceID", labels));
  return polydata;
}

template <class Writer>
void run_writer(Writer* writer, const std::filesystem::path& path) {
  const ScopedVtkMessages messages;
  writer->SetFileName(path.string().c_str());
  const int ok = writer->Write();
  if (ok != 1 || !messages.errors().empty()) {
    fail(path, "VTK writer failed" + (messages.errors().empty() ? std::string() : ": " + messages.errors()));
  }
}

// Runs the reader; an error fails, and so does a warning when nothing was read (VTK's legacy
// reader only warns about short data, then returns an empty dataset).
template <class Reader>
void run_reader(Reader* reader, const std::filesystem::path& path) {
  const ScopedVtkMessages messages;
  reader->SetFileName(path.string().c_str());
  reader->Update();
  if (!messages.errors().empty() || reader->GetErrorCode() != 0) {
    fail(path, "VTK reader failed" + (messages.errors().empty() ? std::string() : ": " + messages.errors()));
  }
  if (!messages.warnings().empty() && reader->GetOutput()->GetNumberOfCells() == 0) {
    fail(path, "VTK reader read nothing: " + messages.warnings());
  }
}

}  // namespace

TriangleSoup read_vtk_polydata(const std::filesystem::path& path, const std::string& label_array) {
  require_file(path);
  const bool legacy = lower_extension(path) == ".vtk";
  const std::string head = file_head(path, 256);
  if (legacy) return read_legacy_vtk_polydata(path, label_array);
  if (head.find("<VTKFile") == std::string::npos && head.find("<?xml") == std::string::npos) {
    fail(path, "not a VTK XML file");
  }
  if (head.find("type=\"PolyData\"") == std::string::npos && head.find("<VTKFile") != std::string::npos) {
    fail(path, "VTK XML file does not hold PolyData");
  }
  auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  run_reader(reader.Get(), path);
  return from_vtk_polydata(reader->GetOutput(), label_array, path);
}

void write_vtk_polydata(const TriangleSoup& soup, const std::filesystem::path& path, bool legacy) {
  const vtkSmartPointer<vtkPolyData> polydata = to_vtk_polydata(soup);
  if (legacy) {
    auto writer = vtkSmartPointer<vtkPolyDataWriter>::New();
    writer->SetInputData(polydata);
    writer->SetFileTypeToBinary();
    // Version 4.2 (a cell list of counts and indices), not VTK 9's 5.1 (offsets and
    // connectivity): Gmsh 4.8 aborts on 5.1 and meshio 5.0 reads no 5.1 POLYDATA; both read 4.2,
    // as every VTK reader does.
    writer->SetFileVersion(vtkDataWriter::VTK_LEGACY_READER_VERSION_4_2);
    run_writer(writer.Get(), path);
  } else {
    auto writer = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
    writer->SetInputData(polydata);
    run_writer(writer.Get(), path);
  }
}

TetMesh read_vtu(const std::filesystem::path& path) {
  require_file(path);
  const std::string head = file_head(path, 256);
  if (head.find("<VTKFile") == std::string::npos || head.find("type=\"UnstructuredGrid\"") == std::string::npos) {
    fail(path, "not a VTK XML UnstructuredGrid file");
  }
  auto reader = vtkSmartPointer<vtkXMLUnstructuredGridReader>::New();
  run_reader(reader.Get(), path);
  vtkUnstructuredGrid* grid = reader->GetOutput();
  TetMesh mesh;
  mesh.points = from_vtk_points(grid->GetPoints());
  vtkCellData* cell_data = grid->GetCellData();
  vtkDataArray* regions = cell_data->GetArray("region");
  if (regions == nullptr) regions = cell_data->GetArray("CellEntityIds");
  vtkDataArray* faces = cell_data->GetArray("face_id");
  if (faces == nullptr) faces = cell_data->GetArray("CellEntityIds");
  const vtkIdType cell_count = grid->GetNumberOfCells();
  for (vtkDataArray* array : {regions, faces}) {
    if (array != nullptr && array->GetNumberOfTuples() != cell_count) {
      fail(path, std::string("cell array '") + array->GetName() + "' has " + std::to_string(array->GetNumberOfTuples()) +
                     " values for " + std::to_string(cell_count) + " cells");
    }
  }
  auto ids = vtkSmartPointer<vtkIdList>::New();
  for (vtkIdType cell = 0; cell < cell_count; ++cell) {
    const int type = grid->GetCellType(cell);
    if (type != VTK_TETRA && type != VTK_TRIANGLE) continue;
    grid->GetCellPoints(cell, ids);
    if (type == VTK_TETRA) {
      mesh.tetrahedra.push_back({static_cast<std::uint32_t>(ids->GetId(0)), static_cast<std::uint32_t>(ids->GetId(1)),
                                 static_cast<std::uint32_t>(ids->GetId(2)), static_cast<std::uint32_t>(ids->GetId(3))});
      mesh.region_labels.push_back(regions != nullptr ? to_label(regions->GetComponent(cell, 0)) : 0);
    } else {
      mesh.boundary_triangles.push_back({static_cast<std::uint32_t>(ids->GetId(0)), static_cast<std::uint32_t>(ids->GetId(1)),
                                         static_cast<std::uint32_t>(ids->GetId(2))});
      mesh.boundary_labels.push_back(faces != nullptr ? to_label(faces->GetComponent(cell, 0)) : 0);
    }
  }
  return mesh;
}

void write_vtu(const TetMesh& mesh, const std::filesystem::path& path) {
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->SetPoints(to_vtk_points(mesh.points));
  const std::size_t tet_count = mesh.tetrahedra.size();
  const std::size_t triangle_count = mesh.boundary_triangles.size();
  grid->Allocate(static_cast<vtkIdType>(tet_count + triangle_count));
  std::vector<std::int32_t> regions(tet_count + triangle_count, 0);
  std::vector<std::int32_t> faces(tet_count + triangle_count, 0);
  std::vector<std::int32_t> kinds(tet_count + triangle_count, 2);
  for (std::size_t t = 0; t < tet_count; ++t) {
    const auto& tet = mesh.tetrahedra[t];
    const vtkIdType ids[4] = {tet[0], tet[1], tet[2], tet[3]};
    grid->InsertNextCell(VTK_TETRA, 4, ids);
    regions[t] = mesh.region_labels[t];
    kinds[t] = 3;
  }
  for (std::size_t t = 0; t < triangle_count; ++t) {
    const auto& triangle = mesh.boundary_triangles[t];
    const vtkIdType ids[3] = {triangle[0], triangle[1], triangle[2]};
    grid->InsertNextCell(VTK_TRIANGLE, 3, ids);
    faces[tet_count + t] = mesh.boundary_labels[t];
  }
  grid->GetCellData()->AddArray(int_array("region", regions));
  grid->GetCellData()->AddArray(int_array("face_id", faces));
  grid->GetCellData()->AddArray(int_array("cell_kind", kinds));
  auto writer = vtkSmartPointer<vtkXMLUnstructuredGridWriter>::New();
  writer->SetInputData(grid);
  run_writer(writer.Get(), path);
}

}  // namespace anatomesh::mesh_io_detail
