// JSON forms of the stage reports, for report.json and the CLI's summaries.
#pragma once

#include <nlohmann/json.hpp>

#include "anatomesh/extraction/extract_surface.h"
#include "anatomesh/features/detect_features.h"
#include "anatomesh/reconstruction/reconstruct.h"
#include "anatomesh/simplification/simplify.h"
#include "anatomesh/smoothing/taubin_smoothing.h"
#include "anatomesh/verification/hausdorff.h"
#include "anatomesh/verification/quality.h"
#include "anatomesh/mesh_io/volume_io.h"
#include "anatomesh/verification/volume_boundary.h"
#include "anatomesh/verification/surface_check.h"
#include "anatomesh/verification/thickness.h"
#include "anatomesh/volume/tetrahedralize.h"

namespace anatomesh::pipeline {

nlohmann::json to_json(const SurfaceCheckReport& report);
nlohmann::json to_json(const TriangleQualityReport& report);
nlohmann::json to_json(const TetQualityReport& report);
nlohmann::json to_json(const Histogram& histogram);
nlohmann::json to_json(const SmoothingReport& report);
nlohmann::json to_json(const ExtractionReport& report);
nlohmann::json to_json(const ReconstructionReport& report);
nlohmann::json to_json(const VolumeReport& report);
nlohmann::json to_json(const OpenFoamReport& report);
nlohmann::json to_json(const FeatureReport& report);
nlohmann::json to_json(const SimplifyReport& report);
nlohmann::json to_json(const HausdorffReport& report);
nlohmann::json to_json(const ThicknessReport& report);
// Closed/manifold/orientation checks plus triangle quality of a surface: the block every
// surface-producing stage adds to its report.
nlohmann::json surface_checks_json(const SurfaceMesh& mesh);

}  // namespace anatomesh::pipeline
