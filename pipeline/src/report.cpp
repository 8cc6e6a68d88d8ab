// JSON forms of the stage reports.
#include "anatomesh/pipeline/report.h"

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
          {"seconds", r.seconds}};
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
  return {{"tetgen_switches", r.tetgen_switches},
          {"surface_triangles", r.surface_triangle_count},
          {"quality", to_json(r.quality)},
          {"seconds", r.seconds}};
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
          {"refusals", refusals},                     {"features", to_json(r.features)},
          {"seconds", r.seconds}};
}

nlohmann::json to_json(const HausdorffReport& r) {
  return {{"max_mm", r.max_mm},
          {"result_to_input_max_mm", r.from_first_max_mm},
          {"input_to_result_max_mm", r.from_second_max_mm},
          {"mean_mm", r.mean_mm},
          {"samples", r.sample_count},
          {"samples_over_bound", r.samples_over_tolerance},
          {"fraction_over_bound", r.fraction_over_tolerance},
          {"sample_spacing_mm", r.sample_spacing_mm},
          {"seconds", r.seconds}};
}

nlohmann::json surface_checks_json(const SurfaceMesh& mesh) {
  nlohmann::json json = to_json(check_surface(mesh));
  json["quality"] = to_json(measure_triangle_quality(mesh));
  const SelfIntersectionReport intersections = find_self_intersections(mesh, 10);
  json["self_intersecting_pairs"] = intersections.intersecting_pair_count;
  return json;
}

}  // namespace anatomesh::pipeline
