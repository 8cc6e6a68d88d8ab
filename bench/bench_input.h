// How the benchmark programs read their inputs: a surface file as it is, or an image turned into
// the surface of all its labels > 0 and smoothed with the project's defaults, as the pipeline does.
// IMAGE#LABEL takes one label instead, its largest component (`anatomesh surface --label LABEL
// --largest-component`, then `anatomesh smooth`): the frog's organs one by one, surfaces that no
// setting was tuned on.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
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

inline bool is_image_name(const std::string& name) {
  return name.ends_with(".mhd") || name.ends_with(".mha") || name.ends_with(".nii") || name.ends_with(".nii.gz") ||
         name.ends_with(".nrrd") || name.ends_with(".nhdr");
}

inline SurfaceMesh read_bench_surface(const std::string& argument) {
  // IMAGE#LABEL only where IMAGE names an image and LABEL is a number: a '#' may be part of a path.
  std::string name = argument;
  std::optional<std::int32_t> label;
  if (const std::size_t hash = argument.rfind('#'); hash != std::string::npos) {
    const std::string digits = argument.substr(hash + 1);
    if (!digits.empty() && digits.find_first_not_of("0123456789") == std::string::npos && is_image_name(argument.substr(0, hash))) {
      name = argument.substr(0, hash);
      label = static_cast<std::int32_t>(std::stoi(digits));
    }
  }
  if (!is_image_name(name)) return read_surface(name);
  const Image volume = read_image(name);
  ExtractionOptions extraction;
  if (label) {
    extraction.labels.push_back(*label);
    extraction.largest_component = true;
  } else {
    for (std::int32_t label = 1; label < 256; ++label) extraction.labels.push_back(label);
  }
  SurfaceMesh mesh = extract_surface(volume, extraction);
  smooth_taubin(mesh, {});
  return mesh;
}

}  // namespace anatomesh::bench
