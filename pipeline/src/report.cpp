// JSON forms of the stage reports.
#include "anatomesh/pipeline/report.h"

#include <cmath>

#include "anatomesh/verification/self_intersection.h"

namespace anatomesh::pipeline {

nlohmann::json to_json(const Histogram& histogram) {
  return {{"lower", histogram.lower}, {"upper", histogram.upper}, {"counts", histogram.counts}};
}

nlohmann::json to_json(const SurfaceCheckReport& r) {
  return {{"vertices", r.vertex_count},
          {"triangles", r.triangle_count},
          {"edges", r.edge_count},
          {"boundary_edges", r.boundary_edge_count},
          {"non_manifold_edges", r.non_manifold_edge_count},
          {"non_manifold_vertices", r.non_manifold_vertex_count},
          {"components", r.component_count},
          {"euler_characteristic", r.euler_characteristic},
          {"genus", r.genus},
          {"closed", r.closed},
          {"manifold", r.manifold},
          {"consistently_oriented", r.consistently_oriented},
          {"outward", r.outward},
          {"cavities", r.cavity_count},
          {"enclosed_volume_mm3", r.enclosed_volume_mm3},
          {"area_mm2", r.area_mm2},
          {"degenerate_triangles", r.degenerate_triangle_count},
          {"duplicate_triangles", r.duplicate_triangle_count}};
}

nlohmann::json to_json(const TriangleQualityReport& r) {
  return {{"min_quality", r.min_quality},
          {"mean_quality", r.mean_quality},
          {"min_angle_deg", r.min_angle_deg},
          {"max_angle_deg", r.max_angle_deg},
          {"quality_histogram", to_json(r.quality)}};
}

nlohmann::json to_json(const TetQualityReport& r) {
  nlohmann::json volumes = nlohmann::json::object();
  for (const auto& [region, volume] : r.volume_per_region_mm3) volumes[std::to_string(region)] = volume;
  nlohmann::json areas = nlohmann::json::object();
  for (const auto& [label, area] : r.boundary_area_per_label_mm2) areas[std::to_string(label)] = area;
  return {{"tetrahedra", r.tetrahedron_count},
          {"points", r.point_count},
          {"min_dihedral_deg", r.min_dihedral_deg},
          {"mean_dihedral_deg", r.mean_dihedral_deg},
          {"max_dihedral_deg", r.max_dihedral_deg},
          {"max_radius_edge_ratio", r.max_radius_edge_ratio},
          {"mean_radius_edge_ratio", r.mean_radius_edge_ratio},
          {"min_volume_mm3", r.min_volume_mm3},
          {"total_volume_mm3", r.total_volume_mm3},
          {"volume_per_region_mm3", volumes},
          {"boundary_area_per_face_id_mm2", areas},
          {"dihedral_histogram_deg", to_json(r.dihedral_deg)}};
}

nlohmann::json to_json(const SmoothingReport& r) {
  return {{"iterations", r.iterations},
          {"moved_vertices", r.moved_vertex_count},
          {"fixed_vertices", r.fixed_vertex_count},
          {"volume_before_mm3", r.volume_before_mm3},
          {"volume_after_mm3", r.volume_after_mm3},
          {"volume_change_percent", r.volume_change_percent},
          {"max_displacement_mm", r.max_displacement_mm},
          {"mean_displacement_mm", r.mean_displacement_mm},
          {"roughness_before_deg", r.roughness_before_deg},
          {"roughness_after_deg", r.roughness_after_deg},
          {"tangential_moves", r.tangential_move_count},
          {"min_quality_before", r.min_quality_before},
          {"min_quality_after", r.min_quality_after},
          {"thickness_held_vertex_count", r.thickness_held_vertex_count},
          {"reverted_vertex_count", r.reverted_vertex_count},
          {"self_intersecting_pairs_after", r.self_intersecting_pairs_after},
          {"seconds", r.seconds}};
}

nlohmann::json to_json(const ReconstructionReport& r) {
  nlohmann::json holes = nlohmann::json::array();
  for (const HoleReport& hole : r.holes) {
    holes.push_back({{"edges", hole.edge_count}, {"perimeter_mm", hole.perimeter_mm}, {"filled", hole.filled}});
  }
  return {{"method", r.method},
          {"input_points", r.input_points},
          {"outliers_removed", r.outliers_removed},
          {"simplification_removed", r.simplification_removed},
          {"points_used", r.points_used},
          {"average_spacing_mm", r.average_spacing_mm},
          {"normals_estimated", r.normals_estimated},
          {"unoriented_points_removed", r.unoriented_points_removed},
          {"raw_triangles", r.raw_triangles},
          {"non_manifold_vertices_split", r.non_manifold_vertices_split},
          {"degenerate_triangles_removed", r.degenerate_triangles_removed},
          {"components_found", r.components_found},
          {"components_removed", r.components_removed},
          {"triangles_removed", r.triangles_removed},
          {"hole_count", r.holes.size()},
          {"holes", holes},
          {"holes_filled", r.holes_filled},
          {"hole_triangles_added", r.hole_triangles_added},
          {"closed", r.closed},
          {"vertices", r.vertices},
          {"triangles", r.triangles},
          {"seconds_preprocessing", r.seconds_preprocessing},
          {"seconds_reconstruction", r.seconds_reconstruction},
          {"seconds_repair", r.seconds_repair}};
}

nlohmann::json to_json(const ExtractionReport& r) {
  return {{"vertices", r.vertex_count},
          {"triangles", r.triangle_count},
          {"components", r.component_count},
          {"components_removed", r.components_removed},
          {"labels_found", r.labels_found},
          {"seconds", r.seconds}};
}

nlohmann::json to_json(const VolumeReport& r) {
  nlohmann::json bands = nlohmann::json::array();
  for (const SizeBand& band : r.size_bands) {
    bands.push_back({{"depth_min_mm", band.depth_min_mm},
                     {"depth_max_mm", std::isinf(band.depth_max_mm) ? nlohmann::json(nullptr) : nlohmann::json(band.depth_max_mm)},
                     {"edges", band.edge_count},
                     {"mean_edge_length_mm", band.mean_edge_length_mm},
                     {"mean_target_size_mm", band.mean_target_size_mm}});
  }
  return {{"tetgen_switches", r.tetgen_switches},
          {"surface_triangles", r.surface_triangle_count},
          {"steiner_points", r.steiner_point_count},
          {"quality", to_json(r.quality)},
          {"size_field", {{"gradation", r.gradation},
                          {"surface_size_min_mm", r.surface_size_min_mm},
                          {"surface_size_mean_mm", r.surface_size_mean_mm},
                          {"surface_size_max_mm", r.surface_size_max_mm},
                          {"surface_sizes_raised", r.surface_sizes_raised},
                          {"background_points", r.background_point_count},
                          {"graded_run_abort", r.graded_run_abort.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.graded_run_abort)},
                          {"bands_by_depth", bands}}},
          {"sliver_repair", {{"below_dihedral_target_before", r.below_dihedral_target_before},
                             {"below_dihedral_target_after", r.below_dihedral_target_after},
                             {"points_moved", r.sliver_points_moved}}},
          {"tetgen_seconds", r.tetgen_seconds},
          {"seconds", r.seconds}};
}

nlohmann::json to_json(const OpenFoamReport& r) {
  nlohmann::json patches = nlohmann::json::array();
  for (const OpenFoamPatch& patch : r.patches) {
    patches.push_back({{"name", patch.name}, {"type", patch.type}, {"face_id", patch.face_id}, {"faces", patch.face_count},
                       {"start_face", patch.start_face}, {"area_mm2", patch.area_mm2}});
  }
  nlohmann::json zones = nlohmann::json::array();
  for (const auto& [name, cells] : r.cell_zones) zones.push_back({{"name", name}, {"cells", cells}});
  nlohmann::json face_zones = nlohmann::json::array();
  for (const auto& [name, faces] : r.face_zones) face_zones.push_back({{"name", name}, {"faces", faces}});
  return {{"points", r.point_count}, {"cells", r.cell_count}, {"faces", r.face_count},
          {"internal_faces", r.internal_face_count}, {"patches", patches}, {"cell_zones", zones}, {"face_zones", face_zones}};
}

nlohmann::json to_json(const FeatureReport& r) {
  return {{"ridge_edges", r.ridge_edge_count},
          {"boundary_edges", r.boundary_edge_count},
          {"label_interface_edges", r.label_interface_edge_count},
          {"feature_line_vertices", r.ridge_vertex_count},
          {"corner_vertices", r.corner_vertex_count}};
}

nlohmann::json to_json(const SimplifyReport& r) {
  nlohmann::json refusals = nlohmann::json::object();
  for (std::size_t i = 0; i < r.refusal_counts.size(); ++i) {
    refusals[std::string(simplify_refusal_name(static_cast<SimplifyRefusal>(i)))] = r.refusal_counts[i];
  }
  return {{"input_vertices", r.input_vertex_count},   {"input_triangles", r.input_triangle_count},
          {"output_vertices", r.output_vertex_count}, {"output_triangles", r.output_triangle_count},
          {"hausdorff_mm", r.hausdorff_mm},           {"collapses", r.collapse_count},
          {"flips", r.flip_count},                    {"relocations", r.relocation_count},
          {"ridge_merges", r.ridge_merge_count},      {"refusals", refusals},
          {"features", to_json(r.features)},
          {"seconds", r.seconds}};
}

nlohmann::json to_json(const HausdorffReport& r) {
  return {{"max_mm", r.max_mm},
          {"result_to_input_max_mm", r.from_first_max_mm},
          {"input_to_result_max_mm", r.from_second_max_mm},
          {"result_to_input_worst_point_mm", {r.from_first_worst_point.x, r.from_first_worst_point.y, r.from_first_worst_point.z}},
          {"input_to_result_worst_point_mm", {r.from_second_worst_point.x, r.from_second_worst_point.y, r.from_second_worst_point.z}},
          {"mean_mm", r.mean_mm},
          {"samples", r.sample_count},
          {"samples_over_bound", r.samples_over_tolerance},
          {"fraction_over_bound", r.fraction_over_tolerance},
          {"sample_spacing_mm", r.sample_spacing_mm},
          {"seconds", r.seconds}};
}

nlohmann::json to_json(const ThicknessReport& r) {
  return {{"search_mm", r.search_mm},
          {"bound", r.bound},
          {"thin_vertices", r.thin_vertex_count},
          {"max_inward_ratio", r.max_inward_ratio},
          {"vertices_over_bound", r.vertices_over_bound},
          {"worst_point_mm", {r.worst_point.x, r.worst_point.y, r.worst_point.z}},
          {"first_percentile_width_ratio", r.first_percentile_width_ratio},
          {"thinnest_before_mm", r.thinnest_before_mm},
          {"thinnest_after_mm", r.thinnest_after_mm},
          {"seconds", r.seconds}};
}

nlohmann::json surface_checks_json(const SurfaceMesh& mesh) {
  nlohmann::json json = to_json(check_surface(mesh));
  json["quality"] = to_json(measure_triangle_quality(mesh));
  const SelfIntersectionReport intersections = find_self_intersections(mesh, 10);
  json["self_intersecting_pairs"] = intersections.intersecting_pair_count;
  // The labels the surface carries and their areas: what a format that drops labels loses, and
  // what issue 5's per-label area bound is measured on.
  nlohmann::json areas = nlohmann::json::object();
  for (const auto& [label, area] : area_per_label(mesh)) areas[std::to_string(label)] = area;
  json["area_per_label_mm2"] = areas;
  return json;
}

}  // namespace anatomesh::pipeline
