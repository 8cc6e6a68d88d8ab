# Surfaces from scanner point clouds (METHOD.md §0, the paper's §2.3): reading point sets, then
# CGAL's point-set processing (outliers, grid simplification, jet normals + MST orientation) and
# Delaunay-based reconstruction (advancing front, scale space) or Poisson, with repair and hole
# filling.  CGAL is heavy to compile (~1 min and ~2 GB per translation unit): it lives only in the
# four cgal_*.cpp files, each kept to one family of CGAL headers so they build in parallel and
# rebuild alone.  point_cloud_io.cpp and reconstruct.cpp are plain C++.
find_package(CGAL 5.5 REQUIRED)
include(CGAL_Eigen3_support)
# CGAL::Parallel_tag (neighbour queries, normals, outliers) needs CGAL's TBB support target.
find_package(TBB REQUIRED)
include(CGAL_TBB_support)

add_library(anatomesh_reconstruction
  src/point_cloud_io.cpp
  src/reconstruct.cpp
  src/cgal_point_processing.cpp
  src/cgal_delaunay_reconstruction.cpp
  src/cgal_poisson.cpp
  src/cgal_mesh_repair.cpp)
target_include_directories(anatomesh_reconstruction PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(anatomesh_reconstruction
  PUBLIC anatomesh_core
  PRIVATE anatomesh_mesh_io CGAL::CGAL CGAL::Eigen3_support CGAL::TBB_support TBB::tbb anatomesh_warnings)
