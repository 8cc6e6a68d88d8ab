// Medit/MMG ASCII .sol files: one scalar or one symmetric tensor per vertex (SolAtVertices).
#pragma once

#include <cstddef>
#include <filesystem>
#include <vector>

#include "anatomesh/core/metric.h"

namespace anatomesh {

struct VertexSolution {
  enum class Kind { kScalar, kTensor } kind = Kind::kScalar;
  std::vector<double> scalars;             // when kScalar, one per vertex
  std::vector<SymmetricMatrix3> tensors;   // when kTensor, one per vertex
  std::size_t size() const { return kind == Kind::kScalar ? scalars.size() : tensors.size(); }
};

// Reads "SolAtVertices" with a single field of type 1 (scalar) or 3 (symmetric tensor).
// The file lists a tensor as m11 m12 m22 m13 m23 m33 (Medit's lower triangle by rows; MMG's
// MMG5_readDoubleSol3D swaps entries 2 and 3 to get its own m11 m12 m13 m22 m23 m33 storage),
// i.e. xx xy yy xz yz zz.  Throws Error naming the file and line on anything else.
VertexSolution read_medit_solution(const std::filesystem::path& path);

// Writes MeshVersionFormatted 2, Dimension 3, SolAtVertices with type 1 or 3 (order as above),
// atomically.  Throws Error naming the file when the column of `solution.kind` is empty.
void write_medit_solution(const VertexSolution& solution, const std::filesystem::path& path);

}  // namespace anatomesh
