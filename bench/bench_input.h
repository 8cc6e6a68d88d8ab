// How the benchmark programs read their inputs: a surface file as it is, or an image turned into
// the surface of all its labels > 0 and smoothed with the project's defaults, as the pipeline does.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>
#include <string>

#include "anatomesh/core/logger.h"
#include "anatomesh/core/surface_mesh.h"
#include "anatomesh/extraction/extract_surface.h"
#include "anatomesh/image_io/image_io.h"
#include "anatomesh/mesh_io/surface_io.h"
#include "anatomesh/smoothing/taubin_smoothing.h"

namespace anatomesh::bench {

// The library's log on stderr when VERBOSE is set in the environment (the benches print tables).
class StderrLogger final : public Logger {
 public:
  void log(LogLevel, std::string_view message) const override {
    if (std::getenv("VERBOSE")) std::fprintf(stderr, "%.*s\n", static_cast<int>(message.size()), message.data());
  }
};

inline SurfaceMesh read_bench_surface(const std::string& name) {
  const bool image = name.ends_with(".mhd") || name.ends_with(".mha") || name.ends_with(".nii") || name.ends_with(".nii.gz") ||
                     name.ends_with(".nrrd") || name.ends_with(".nhdr");
  if (!image) return read_surface(name);
  const Image volume = read_image(name);
  ExtractionOptions extraction;
  for (std::int32_t label = 1; label < 256; ++label) extraction.labels.push_back(label);
  SurfaceMesh mesh = extract_surface(volume, extraction);
  smooth_taubin(mesh, {});
  return mesh;
}

}  // namespace anatomesh::bench
