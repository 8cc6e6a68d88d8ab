// Exact 2D Euclidean distance maps of binary masks with anisotropic pixels (Felzenszwalb and Huttenlocher 2012).
#pragma once

#include <cstddef>
#include <vector>

namespace anatomesh::contours_detail {

// Squared distance (mm^2) from every pixel centre to the nearest pixel centre where
// feature[n] is true, on a width x height raster (row-major, x fastest) with pixel sizes
// spacing_x, spacing_y. Pixels with no feature anywhere get a very large value.
std::vector<double> squared_distance_map(const std::vector<unsigned char>& feature, std::size_t width, std::size_t height,
                                         double spacing_x, double spacing_y);

// Signed distance (mm) of a mask: positive outside (distance to the nearest inside pixel
// centre minus half a pixel), negative inside (minus the distance to the nearest outside pixel
// centre, plus half a pixel), so the zero level lies halfway between inside and outside
// centres and magnitudes approximate the distance to that boundary. A mask with no inside
// pixel is `outside_value` everywhere; one with no outside pixel is -outside_value.
std::vector<float> signed_distance_map(const std::vector<unsigned char>& inside, std::size_t width, std::size_t height,
                                       double spacing_x, double spacing_y, float outside_value);

// Moves every value within `margin` of 0 to +-margin (keeping its side; 0 goes outside). Flying
// edges puts a vertex at the zero crossing of each edge: with a node value of 1e-8 mm three
// vertices around that node land within float rounding of it and make zero-area triangles.
// A margin of a thousandth of a voxel keeps them apart and moves the surface by no more.
void keep_off_zero(std::vector<float>& values, float margin);

}  // namespace anatomesh::contours_detail
