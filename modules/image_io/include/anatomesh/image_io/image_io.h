// Reading and writing scalar 3D images (NIfTI, MetaImage, NRRD, legacy VTK, DICOM series) as anatomesh::Image.
//
// Physical space is ITK's: LPS (x grows to the patient's Left, y to Posterior, z to
// Superior). NIfTI files store RAS; ITK negates their first two physical axes on read and
// back on write, and we keep what ITK reports, so every image anatomesh reads from any format
// lives in the same LPS frame and meshes from a NIfTI and a DICOM of one scan coincide.
#pragma once

#include <filesystem>
#include <string>

#include "anatomesh/core/image.h"

namespace anatomesh {

// Reads NIfTI (.nii, .nii.gz), MetaImage (.mha, .mhd + raw/zraw), NRRD (.nrrd, .nhdr with
// detached data files, including a header listing many data files such as a slice stack),
// legacy VTK structured points (.vtk; the first scalar array) and a DICOM series folder
// (`path` is a directory: GDCM series reader, first series, slices sorted by position).
// Any scalar pixel type is converted to float. Origin, spacing and the full direction matrix
// are kept (Image::direction row-major, column c = physical direction of index axis c).
// Throws Error naming the file when it is missing, in a format none of the readers accept
// (the message lists the supported formats), empty, 2D, 4D with several volumes, or has
// several components per voxel (the message gives the count).
Image read_image(const std::filesystem::path& path);

// Writes by extension: .nii, .nii.gz, .mha, .mhd (+ .zraw), .nrrd, .vtk. The file is written
// into a temporary folder beside the target and renamed into place, so a failed or interrupted
// write never leaves a half-written file under the final name.
// `pixel_type` is "uint8", "int16", "uint16" or "float" (label maps: uint8 or uint16); integer
// types round to the nearest integer and a value outside the type's range is an Error naming
// the voxel. Legacy VTK structured points cannot store a direction matrix: writing an image whose
// direction is not the identity to .vtk is an Error (use .nii, .mha, .mhd or .nrrd).
void write_image(const Image& image, const std::filesystem::path& path, const std::string& pixel_type = "float");

// Writes a DICOM series, one file per k slice (slice0001.dcm, ...), with Image Position
// Patient per slice and Image Orientation Patient from the first two direction columns, so
// read_image(folder) restores the geometry. The slice normal is reconstructed on reading
// from the slice positions; a direction whose third column opposes the cross product of the
// first two (negative determinant) therefore reads back with k reversed, the same voxels at
// the same physical positions. `pixel_type` is "uint8", "int16" or "uint16" (DICOM stores
// integers). The folder must not exist or be empty; it is filled through a temporary sibling
// folder that is renamed into place.
void write_dicom_series(const Image& image, const std::filesystem::path& folder, const std::string& pixel_type = "int16");

}  // namespace anatomesh
