// The table of every configuration key, and the parsing and formatting that it drives.
#include "anatomesh/pipeline/config_schema.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>

#include "anatomesh/core/error.h"

namespace anatomesh::pipeline {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
using Strings = std::vector<std::string>;
using Integers = std::vector<std::int64_t>;
using Reals = std::vector<double>;

// The size keys the metric and remesh sections share (read by the runner's read_metric_sizes).
constexpr const char* kHMinHelp = "Smallest size (MMG's hmin). Not given: 0.001 of the bounding-box diagonal (at most h_max).";
constexpr const char* kHMaxHelp = "Largest size (MMG's hmax). Not given: 0.1 of the bounding-box diagonal (at least h_min).";
constexpr const char* kHSizeHelp = "Constant user size (MMG's hsiz), intersected with the geometric metric. Not given: none.";
constexpr const char* kCornerProximityHelp =
    "A corner's size is at most its distance to the nearest other corner (never below h_min), so that the "
    "kept edges between close corners are unit edges and the triangles around them are made to their scale "
    "instead of needles; more triangles where corners crowd (carved reliefs, noisy scans, marching-cubes "
    "organs: the frog's liver at 0.5% goes from 88.8% to 96.6% unit edges). Corners on label interfaces keep "
    "their curvature sizes. The added points lie on the smooth support, so label areas grow toward the smooth "
    "surface's and can pass the 1% bound measured against the coarser geometric mesh (the frog's label 4 at "
    "0.5%: +1.6%): the remesh stage then meshes again without it and reports corner_proximity_fallback.";

// Defaults follow the paper (Taubin λ = 0.33, μ = −0.34) and TetGen's documented ranges; sizes
// are millimetres because every input is converted to physical coordinates on reading.
const std::vector<KeyDescriptor>& table() {
  static const std::vector<KeyDescriptor> keys = {
      // ----- case ----------------------------------------------------------------------
      {"", "name", ValueType::kString, "", std::string("case"), 0, 0, {},
       "Case name; the outputs go to <output_directory>/<name>/. In a batch each case needs its own name.", "-"},
      {"", "input", ValueType::kPath, "", {}, 0, 0, {},
       "Input file: a label map or grey image (.nii, .nii.gz, .mha, .mhd, .nrrd, .nhdr, .vtk, or a DICOM folder) "
       "or a surface mesh (.stl, .obj, .ply, .off, .vtp, .vtk, .mesh), a slice stack (a folder, a file pattern such "
       "as slices/ct%03d.png or slices/*.tif, a NRRD header naming the slice files) or a slice-contour file "
       "(.contours text or .vtp polylines; see docs/architecture.md). "
       "Give either input or phantom.shape.", "INPUT"},
      {"", "input_kind", ValueType::kEnum, "", std::string("auto"), 0, 0, {"auto", "image", "surface", "points", "slices", "contours"},
       "How to read input: auto decides by extension (.vtk is tried as an image first; .xyz, .pts, and a .ply or .off "
       "without faces are point clouds, whose 'surface' stage is the reconstruct section; .contours files are slice "
       "contours; a file pattern with %, * or ? and a folder of 2D image or raw files are slice stacks; "
       "'slices' also reads a .nhdr or DICOM folder as a stack, 'contours' also a .vtp of polylines).", ""},
      {"", "output_directory", ValueType::kPath, "", std::string("anatomesh_output"), 0, 0, {},
       "Folder for every case's outputs and report.json.", ""},
      {"", "stages", ValueType::kStringList, "", Strings{"surface", "smooth", "volume"}, 0, 0,
       {"surface", "smooth", "simplify", "metric", "remesh", "volume"},
       "Stages to run, in this order. 'surface' extracts a surface from an image; for a surface-mesh input "
       "it is skipped when stages is not given. 'simplify' (the geometric mesh) is not in the default "
       "chain: its coarse, curvature-sized triangles are not yet a computational mesh for TetGen. 'metric' "
       "computes the geometric metric of the current surface and writes metric.sol with metric.mesh. 'remesh' "
       "turns the current surface (usually the geometric mesh; docs/benchmarks.md measures remeshing the smoothed surface "
       "directly) into a unit mesh for its metric, the computational "
       "mesh, written as computational.mesh + computational.sol; a volume stage after it takes its sizes from that metric.", "-"},
      // ----- phantom --------------------------------------------------------------------
      {"phantom", "shape", ValueType::kEnum, "", {}, 0, 0, {"sphere", "torus", "bifurcation_aneurysm", "nested_spheres"},
       "Generate a synthetic label map of this analytic shape instead of reading input.", "NAME"},
      {"phantom", "size", ValueType::kReal, "mm", 40.0, 1.0, 10000.0, {}, "Edge of the cubic field of view.", ""},
      {"phantom", "spacing", ValueType::kRealList, "mm", Reals{0.5, 0.5, 0.5}, 1e-3, 100.0, {},
       "Voxel size along i, j, k (three values; anisotropic allowed).", ""},
      {"phantom", "rotation_deg", ValueType::kReal, "deg", 0.0, -360.0, 360.0, {},
       "Rotation of the image direction matrix about (1,1,1); the physical shape does not move.", ""},
      {"phantom", "flip_k", ValueType::kBool, "", false, 0, 0, {}, "Flip the third index axis (a left-handed direction matrix).", ""},
      {"phantom", "noise", ValueType::kReal, "", 0.0, 0.0, 1.0, {},
       "Probability that a voxel next to the boundary flips its label.", ""},
      {"phantom", "seed", ValueType::kInteger, "", std::int64_t{1}, 0, 4294967295.0, {}, "Random seed of the noise.", ""},
      // ----- surface (extraction) ----------------------------------------------------------
      {"surface", "labels", ValueType::kIntegerList, "", {}, -2147483648.0, 2147483647.0, {},
       "Labels inside the object (label-map mode). Not given and no threshold: every integer label above 0. The "
       "surface is the boundary of their union, each triangle labelled by the voxel inside it; a label enclosed by the "
       "others has no triangle, and the stage warns of it.", "label"},
      {"surface", "threshold", ValueType::kReal, "image units", {}, -kInfinity, kInfinity, {},
       "Grey-image mode: the iso-value separating inside from outside.", ""},
      {"surface", "inside", ValueType::kEnum, "", std::string("above"), 0, 0, {"above", "below"},
       "Grey-image mode: whether the inside is above or below the threshold.", ""},
      {"surface", "largest_component", ValueType::kBool, "", false, 0, 0, {},
       "Keep only the connected surface component of largest area.", ""},
      // ----- slices (slice-stack input) -----------------------------------------------------
      {"slices", "pattern", ValueType::kString, "", {}, 0, 0, {},
       "When input is a folder: the slice file names in it, a printf pattern (ct%03d.png) or a glob (*.tif). "
       "Not given: every .png/.tif/.tiff/.jpg/.jpeg/.bmp (and .raw with raw_size) file, in natural name order.", ""},
      {"slices", "first_index", ValueType::kInteger, "", {}, -1e9, 1e9, {},
       "First slice: the pattern's index (printf), or the position in the sorted list (folder, glob). "
       "Not given: 0 or 1, whichever exists.", ""},
      {"slices", "last_index", ValueType::kInteger, "", {}, -1e9, 1e9, {},
       "Last slice (inclusive); every slice up to it must exist. Not given: the last of the consecutive run.", ""},
      {"slices", "pixel_spacing", ValueType::kRealList, "mm", {}, 1e-6, 1e4, {},
       "In-plane pixel size along i and j (two values). Not given: what the files say, else 1 mm.", ""},
      {"slices", "slice_spacing", ValueType::kReal, "mm", 1.0, 1e-6, 1e4, {},
       "Distance between the centres of adjacent 2D slices (the slice thickness for contiguous slices).", ""},
      {"slices", "raw_size", ValueType::kIntegerList, "", {}, 1, 1e6, {},
       "Headerless raw slices: width and height in pixels (two values); required for .raw files.", ""},
      {"slices", "raw_pixel_type", ValueType::kEnum, "", std::string("uint16"), 0, 0,
       {"uint8", "int8", "uint16", "int16", "uint32", "int32", "float", "double"}, "Raw slices: the pixel type.", ""},
      {"slices", "raw_endianness", ValueType::kEnum, "", std::string("little"), 0, 0, {"little", "big"},
       "Raw slices: byte order of multi-byte pixels.", ""},
      {"slices", "raw_header_bytes", ValueType::kInteger, "", std::int64_t{0}, 0, 1e9, {},
       "Raw slices: bytes to skip at the start of every file.", ""},
      {"slices", "interpolation", ValueType::kEnum, "", std::string("shape_based"), 0, 0, {"shape_based", "none"},
       "Thick slices (slice spacing above max_anisotropy times the pixel size) are resampled between slices before "
       "extraction: label maps by interpolating signed distance maps, grey images linearly; 'none' extracts the "
       "stack as it is (ledges one slice tall).", ""},
      {"slices", "max_anisotropy", ValueType::kReal, "", 1.5, 1.01, 100.0, {},
       "Slices count as thick when their spacing exceeds this many times the finer in-plane pixel size.", ""},
      // ----- contours (slice-contour input) -------------------------------------------------
      {"contours", "pixel_size", ValueType::kReal, "mm", 0.0, 0.0, 1e4, {},
       "Raster pixel of each slice's signed distance field; 0 = automatic (1/128 of the contours' larger extent, "
       "finer for narrow contours).", ""},
      {"contours", "z_step", ValueType::kReal, "mm", 0.0, 0.0, 1e4, {},
       "Sample spacing of the field between slices; 0 = the pixel size (near-cubic voxels).", ""},
      // ----- smooth -------------------------------------------------------------------------
      {"smooth", "iterations", ValueType::kInteger, "", std::int64_t{50}, 0, 100000, {},
       "Taubin lambda|mu iterations (the paper uses 150 on raw staircases).", ""},
      {"smooth", "lambda", ValueType::kReal, "", 0.33, 1e-6, 0.999999, {}, "Positive Taubin step, 0 < lambda < 1.", ""},
      {"smooth", "mu", ValueType::kReal, "", -0.34, -0.999999, -1e-6, {},
       "Negative Taubin step; must satisfy mu < -lambda so the object does not shrink.", ""},
      {"smooth", "weighting", ValueType::kEnum, "", std::string("uniform"), 0, 0, {"uniform", "inverse_distance"},
       "Laplacian weights over the first ring: 1/valence, or proportional to 1/edge length.", ""},
      {"smooth", "keep_boundaries", ValueType::kBool, "", true, 0, 0, {}, "Keep open-boundary vertices fixed.", ""},
      {"smooth", "keep_label_interfaces", ValueType::kBool, "", true, 0, 0, {},
       "Keep vertices between triangles of different labels fixed.", ""},
      {"smooth", "prevent_self_intersections", ValueType::kBool, "", true, 0, 0, {},
       "Where the smoothed surface crosses itself (a folded thin sheet, a closed narrow gap), take back the "
       "smoothing of the vertices of the crossing triangles, then of their rings, by halves (1/2, 1/4, 1/8, then "
       "all) until no new crossing is left.", ""},
      {"smooth", "tangential_iterations", ValueType::kInteger, "", std::int64_t{10}, 0, 1000, {},
       "Sweeps of tangential relaxation after the filter: each free vertex moves halfway toward the centroid of "
       "its ring within its tangent plane, when that raises the worst quality of its triangles and turns none of "
       "their normals by more than 30 deg. Evens out marching-cubes slivers, whose noisy normals would become "
       "ridges and corners for the later stages; 0 turns it off.", ""},
      {"smooth", "min_thickness_fraction", ValueType::kReal, "", 0.5, 0.0, 0.9, {},
       "The least fraction of its width that a thin part keeps. The filter does not shrink an organ, but it "
       "thins a strand or sheet a voxel or two across (50 iterations took a 1 x 1.5 mm strand of the frog's "
       "label map to 0.15 x 0.2 mm). Each vertex may move inward by at most (1 - this) / 2 of its local "
       "thickness, the distance along its inward normal to the far side of the input surface (looked for up "
       "to 8 mean edge lengths; thicker parts are never held), after the filter and the tangential sweeps alike. "
       "The report's thickness block measures it apart from the smoothing, and a vertex past the bound fails the "
       "stage. 0 turns the bound off.", ""},
      {"smooth", "preserve_ridges", ValueType::kBool, "", false, 0, 0, {},
       "Detect ridges first and let ridge vertices move only along them. Off by default: on raw voxel "
       "surfaces every staircase step looks like a ridge.", ""},
      {"smooth", "ridge_angle_deg", ValueType::kReal, "deg", 45.0, 1.0, 179.0, {},
       "With preserve_ridges: an edge whose two triangles' normals differ by more than this is a ridge.", ""},
      // ----- simplify -------------------------------------------------------------------------
      {"simplify", "hausdorff", ValueType::kReal, "mm", {}, 1e-9, 1e9, {},
       "Tolerance epsilon: every point of the result within this distance of the input and back "
       "(two-sided Hausdorff). Give this or hausdorff_relative.", ""},
      {"simplify", "hausdorff_relative", ValueType::kReal, "", 0.001, 1e-7, 0.5, {},
       "Tolerance as a fraction of the bounding-box diagonal (0.001 = 0.1%); used when hausdorff is not given.", ""},
      {"simplify", "normal_angle_deg", ValueType::kReal, "deg", 30.0, 1.0, 90.0, {},
       "Normal cone theta: every triangle within this angle of the input's normal at each of its vertices (those "
       "made by the closing repair of triangles below quality 0.1 within 60 degrees, or theta if wider). Smaller "
       "keeps the geometric mesh closer to the input with more triangles; for a geometric mesh that a remesh stage "
       "follows, 20 gives the remesher a better support (over the benchmark surfaces, half as many triangles below "
       "quality 0.3 in the computational mesh; the built-in demo uses 20).", ""},
      {"simplify", "ridge_angle_deg", ValueType::kReal, "deg", 45.0, 1.0, 179.0, {},
       "Edges whose triangles' normals differ by more than this are ridges, kept with their corners.", ""},
      {"simplify", "min_quality", ValueType::kReal, "", 0.2, 0.01, 0.99, {},
       "Shape floor (4*sqrt(3)*area/sum of squared edges, 1 = equilateral) for new triangles, unless they "
       "are no worse than the ones they replace. Not given in a config whose stages also remesh: 0.5, a better "
       "support for the remesher (over 48 frog organ rows, rows with a computational-mesh triangle below 0.3 "
       "14 -> 9 at the default 30 deg cone and 12 -> 6 at 20 deg, all rows at 95% unit edges or more, for "
       "10-30% more geometric-mesh triangles); give 0.2 there to keep the geometric mesh smallest.", ""},
      {"simplify", "passes", ValueType::kInteger, "", std::int64_t{4}, 1, 100, {},
       "Rounds of collapses, flips and vertex relocation.", ""},
      // ----- metric ---------------------------------------------------------------------------
      {"metric", "hausdorff", ValueType::kReal, "mm", {}, 1e-9, 1e9, {},
       "Tolerance epsilon: every chord of the sizes stays within this distance of the surface (MMG's hausd). "
       "Give this or hausdorff_relative.", ""},
      {"metric", "hausdorff_relative", ValueType::kReal, "", 0.001, 1e-7, 0.5, {},
       "Tolerance as a fraction of the bounding-box diagonal (0.001 = 0.1%); used when hausdorff is not given.", ""},
      {"metric", "h_min", ValueType::kReal, "mm", {}, 1e-9, 1e9, {},
       kHMinHelp, ""},
      {"metric", "h_max", ValueType::kReal, "mm", {}, 1e-9, 1e9, {},
       kHMaxHelp, ""},
      {"metric", "h_size", ValueType::kReal, "mm", {}, 1e-9, 1e9, {},
       kHSizeHelp, ""},
      {"metric", "size_file", ValueType::kPath, "", {}, 0, 0, {},
       "Medit .sol of user sizes (type 1) or metric tensors (type 3; an isotropic run takes each tensor's smallest size), "
       "one per surface vertex in the surface's order (the vertices its triangles use: a vertex of the file that no "
       "triangle uses has none), "
       "intersected with the geometric metric; sizes below h_min are raised to it (as MMG truncates a given metric).", ""},
      {"metric", "gradation", ValueType::kReal, "", 1.3, 1.0, 1e6, {},
       "Gradation beta (MMG's hgrad): along every edge, sizes grow by at most a factor beta per unit length in "
       "the metric (h_B <= h_A + |AB| ln beta). 1 forces uniform sizes; a huge value leaves the field ungraded.", ""},
      {"metric", "anisotropic", ValueType::kBool, "", false, 0, 0, {},
       "Write metric tensors (sizes along both principal directions) instead of isotropic sizes (the smaller one).", ""},
      {"metric", "corner_proximity", ValueType::kBool, "", true, 0, 0, {},
       kCornerProximityHelp, ""},
      {"metric", "ridge_angle_deg", ValueType::kReal, "deg", 45.0, 1.0, 179.0, {},
       "Edges whose triangles' normals differ by more than this are ridges; curvature is estimated on each side.", ""},
      {"metric", "rings", ValueType::kInteger, "", std::int64_t{2}, 1, 4, {},
       "Rings of neighbours in each vertex's curvature fit; 3 averages more noise away on rough scans.", ""},
      // ----- remesh ---------------------------------------------------------------------------
      {"remesh", "hausdorff", ValueType::kReal, "mm", {}, 1e-9, 1e9, {},
       "Tolerance epsilon (MMG's hausd): the computational mesh stays within this distance of its input and back "
       "(two-sided Hausdorff); the geometric metric is sized for epsilon/2, so that edges up to sqrt(2) in the "
       "metric keep within epsilon. Give this or hausdorff_relative.", ""},
      {"remesh", "hausdorff_relative", ValueType::kReal, "", 0.001, 1e-7, 0.5, {},
       "Tolerance as a fraction of the input's bounding-box diagonal (0.001 = 0.1%); used when hausdorff is not given.", ""},
      {"remesh", "h_min", ValueType::kReal, "mm", {}, 1e-9, 1e9, {},
       "Smallest size (MMG's hmin). Not given: 0.001 of the bounding-box diagonal (at most h_max). The Hausdorff "
       "tolerance comes first: an edge whose collapse would take the surface farther than it from the input stays "
       "shorter (the report counts edges_shorter_than_h_min, and the run warns past a tenth).", ""},
      {"remesh", "h_max", ValueType::kReal, "mm", {}, 1e-9, 1e9, {},
       kHMaxHelp, ""},
      {"remesh", "h_size", ValueType::kReal, "mm", {}, 1e-9, 1e9, {},
       kHSizeHelp, ""},
      {"remesh", "metric_file", ValueType::kPath, "", {}, 0, 0, {},
       "Medit .sol of user sizes (type 1) or tensors (type 3; an isotropic run takes each tensor's smallest size), one per "
       "vertex of the remesh stage's input (the vertices its triangles use, in their order), intersected "
       "with the geometric metric (MMG's -sol); sizes below h_min are raised to it.", ""},
      {"remesh", "line_tolerance", ValueType::kReal, "", 0.25, 0.01, 1.0, {},
       "Tolerance of the feature lines (ridges, open boundaries, label interfaces and cap rims) as a fraction of "
       "epsilon: each line vertex's size also comes from the line's own curvature at this tighter tolerance, so that "
       "small labels and caps keep their areas (a cap of radius r loses about (4/3) s / r of its area to a chord sagitta s).", ""},
      {"remesh", "gradation", ValueType::kReal, "", 1.3, 1.0, 1e6, {},
       "Gradation beta (MMG's hgrad): sizes grow by at most a factor beta per unit length in the metric, along the "
       "edges of the mesh the metric is computed on (the remesh stage's input). The computational mesh's metric "
       "(OUT.sol) is that field at its own vertices, where it can grow faster over the shorter edges: the report "
       "measures its gradation (max, mean).", ""},
      {"remesh", "anisotropic", ValueType::kBool, "", false, 0, 0, {},
       "Remesh in the anisotropic metric (sizes along both principal directions) instead of the isotropic one.", ""},
      {"remesh", "corner_proximity", ValueType::kBool, "", true, 0, 0, {},
       kCornerProximityHelp, ""},
      {"remesh", "ridge_angle_deg", ValueType::kReal, "deg", 45.0, 1.0, 179.0, {},
       "Edges whose triangles' normals differ by more than this are ridges (MMG's ar): remeshed along their curves, "
       "with their corners kept.", ""},
      {"remesh", "normal_angle_deg", ValueType::kReal, "deg", 45.0, 1.0, 90.0, {},
       "Normal cone theta: every new triangle within this angle of the support's normal at its smooth vertices (at its "
       "centre when it has none), or no farther than the triangles it replaces.", ""},
      {"remesh", "min_quality", ValueType::kReal, "", 0.3, 0.01, 0.99, {},
       "Quality floor in the metric for collapses, flips and moves, unless the triangles replaced were worse.", ""},
      {"remesh", "iterations", ValueType::kInteger, "", std::int64_t{10}, 1, 100, {},
       "Rounds of split, collapse, flip and relocation (fewer when a round changes nothing).", ""},
      {"remesh", "max_triangles", ValueType::kInteger, "", std::int64_t{5000000}, 1000, 1e9, {},
       "The most triangles the metric may ask for, estimated before any work (its area over a unit "
       "triangle's); more is refused with the estimate (a thin slab whose corners were held to h_min grew past "
       "a million triangles and ran on). Raise it when that many are wanted.", ""},
      // ----- volume ---------------------------------------------------------------------------
      {"volume", "quality", ValueType::kReal, "", 1.5, 1.0, 100.0, {},
       "Radius-edge ratio TetGen's refinement enforces (TetGen -q). A target, not a guarantee: the surface is kept, "
       "so a tetrahedron that rests on coarse surface triangles may stay above it; the report gives the largest "
       "ratio measured and the run warns when it is over.", ""},
      {"volume", "min_dihedral_deg", ValueType::kReal, "deg", 10.0, 0.0, 18.0, {},
       "Minimum dihedral angle TetGen's quality refinement aims for (TetGen -q's second value); larger bounds may "
       "keep TetGen from finishing. A target, as quality is: the report gives the smallest angle measured.", ""},
      {"volume", "max_volume", ValueType::kReal, "mm^3", 0.0, 0.0, kInfinity, {},
       "Upper bound on each tetrahedron's volume (TetGen -a); 0 means no bound.", ""},
      {"volume", "timeout_seconds", ValueType::kReal, "s", 600.0, 1.0, 86400.0, {},
       "Each TetGen run goes in a child process that is stopped after this long (two runs when volume_gradation is "
       "on: the background mesh, then the graded one).", ""},
      {"volume", "preflight", ValueType::kBool, "", true, 0, 0, {},
       "Check the surface (closed, manifold, no self-intersection, no degenerate triangle) before TetGen.", ""},
      {"volume", "volume_gradation", ValueType::kReal, "", 1.3, 0.0, 10.0, {},
       "Growth of the target edge length away from the surface (the paper's dilution): h(x) = h(s) + (G-1)*|x-s| "
       "from the nearest surface vertex s, imposed by a second TetGen run (-m). 1 <= G <= 10; 0 = off (one run).", ""},
      {"volume", "surface_metric", ValueType::kPath, "", {}, 0, 0, {},
       "Medit .sol with the target size at every surface vertex (scalar sizes in mm, or metric tensors, whose "
       "smallest size is taken), in the surface's vertex order. Not given: the field of the metric stage when the "
       "case runs one, else the mean length of each vertex's edges. A size below a quarter of its vertex's shortest "
       "edge is raised to that (the surface is kept, so nothing finer fits next to it; the report counts them).", ""},
      {"volume", "optimization_level", ValueType::kInteger, "", std::int64_t{2}, 0, 10, {},
       "TetGen -O: effort of its flip and smoothing optimisation against slivers (TetGen's default 2).", ""},
      {"volume", "repair_slivers", ValueType::kBool, "", true, 0, 0, {},
       "After TetGen, move interior points of tetrahedra still below min_dihedral_deg (the surface never moves).", ""},
      {"volume", "cap_open_ends", ValueType::kBool, "", false, 0, 0, {},
       "Close every open boundary loop (vessel ends) with a flat cap of its own face id, numbered from the largest "
       "face id + 1 by decreasing perimeter, before meshing. With a remesh stage in the case the caps are made before "
       "it, so they are remeshed with the wall.", ""},
      {"volume", "face_names", ValueType::kStringList, "", {}, 0, 0, {},
       "Names of boundary face ids as ID=NAME (e.g. [\"1=wall\", \"2=inlet\", \"3=outlet_1\"]): Gmsh physical "
       "names and OpenFOAM patches (type wall when the name contains 'wall'). Unnamed ids are face_<id>. A name is a word "
       "(letters, digits, '_', '-', '.'; no spaces, quotes, brackets, ';' or slashes) of at most 128 characters, each "
       "given to one id; checked before any meshing. Gmsh needs positive physical tags: face id 0 and below are written "
       "as tags above the largest id, with their names.", "face_name"},
      {"volume", "region_names", ValueType::kStringList, "", {}, 0, 0, {},
       "Names of regions as ID=NAME: Gmsh physical names and OpenFOAM cellZones. Unnamed regions are region_<id>. Names "
       "as for face_names; region 0 and below get Gmsh tags above the largest region, with their names.",
       "region_name"},
      // ----- reconstruct (point clouds) ---------------------------------------------------------
      {"reconstruct", "method", ValueType::kEnum, "", std::string("advancing-front"), 0, 0,
       {"advancing-front", "scale-space", "poisson"},
       "advancing-front interpolates the points with Delaunay triangles; scale-space does the same on jet-smoothed "
       "copies (noisy scans); poisson fits an implicit surface to oriented normals (estimated when absent) and is "
       "closed by construction.", ""},
      {"reconstruct", "scale", ValueType::kReal, "", 1.0, 1e-9, 1e9, {},
       "Multiplies every input coordinate so that lengths are millimetres, e.g. 1000 for a scan in metres.", ""},
      {"reconstruct", "neighbors", ValueType::kInteger, "", std::int64_t{18}, 6, 200, {},
       "k of the nearest-neighbour queries: average spacing, outlier scores, jet normals, MST orientation, "
       "scale-space smoothing.", ""},
      {"reconstruct", "outlier_percentage", ValueType::kReal, "%", 5.0, 0.0, 50.0, {},
       "Outlier removal: at most this percentage of the points, those with the largest RMS distance to their k "
       "neighbours, is removed; 0 = none.", ""},
      {"reconstruct", "outlier_spacing_factor", ValueType::kReal, "", 3.0, 1.0, 100.0, {},
       "Of those, only points whose RMS neighbour distance exceeds this multiple of the average spacing are "
       "outliers, so a clean scan loses nothing.", ""},
      {"reconstruct", "grid_cell", ValueType::kReal, "mm", 0.0, 0.0, kInfinity, {},
       "Grid simplification: one point per cubic cell of this edge (after scale); 0 keeps every point.", ""},
      {"reconstruct", "fill_holes", ValueType::kBool, "", false, 0, 0, {},
       "Fill every hole the reconstruction leaves (triangulated, refined and faired) so that the surface is closed "
       "and can be volume-meshed. The holes are reported either way.", ""},
      {"reconstruct", "largest_component", ValueType::kBool, "", true, 0, 0, {},
       "Keep only the component with the most triangles; off: drop only components below 1% of it.", ""},
      {"reconstruct", "label", ValueType::kInteger, "", std::int64_t{1}, -2147483648.0, 2147483647.0, {},
       "Label of every reconstructed triangle.", ""},
      {"reconstruct", "radius_ratio_bound", ValueType::kReal, "", 5.0, 0.1, 1000.0, {},
       "advancing-front: the largest radius-edge ratio of a candidate triangle (CGAL's default).", ""},
      {"reconstruct", "beta", ValueType::kReal, "rad", 0.52, 0.01, 3.1, {},
       "advancing-front: the sharpest turn between neighbouring triangles the front may take (CGAL's default).", ""},
      {"reconstruct", "max_perimeter", ValueType::kReal, "", 30.0, 0.0, 1000.0, {},
       "advancing-front: refuse triangles whose perimeter exceeds this many average spacings, so the front leaves "
       "holes instead of bridging concavities and unscanned regions far from the object; 0 = no bound.", ""},
      {"reconstruct", "scale_space_iterations", ValueType::kInteger, "", std::int64_t{4}, 1, 100, {},
       "scale-space: jet-smoothing iterations before meshing.", ""},
      {"reconstruct", "poisson_distance", ValueType::kReal, "", 0.375, 0.01, 10.0, {},
       "poisson: the surface mesher's distance bound, in average point spacings (smaller follows the points more "
       "closely, with more triangles).", ""},
      // ----- output ---------------------------------------------------------------------------
      {"output", "surface_files", ValueType::kStringList, "", Strings{"surface.vtp"}, 0, 0, {},
       "Surface files written in the case folder (plain file names); the format follows the extension "
       "(.stl, .obj, .ply, .off, .vtp, .vtk, .mesh).", "-o"},
      {"output", "volume_files", ValueType::kStringList, "", Strings{"volume.vtu", "volume.msh", "volume.mesh"}, 0, 0, {},
       "Volume files written in the case folder, plain file names (.vtu, .msh = Gmsh 4.1, .mesh = Medit).", "-o"},
      {"output", "openfoam_directory", ValueType::kString, "", {}, 0, 0, {},
       "Also write the volume as an OpenFOAM case folder of this name in the case folder (constant/polyMesh with "
       "one patch per face id and a cellZone per region, plus system/controlDict when missing).", "openfoam"},
  };
  return keys;
}

const std::vector<SectionDescriptor>& sections() {
  static const std::vector<SectionDescriptor> list = {
      {"", "The case: what to read, what to run, where to write."},
      {"phantom", "A synthetic label map with analytic geometry, instead of an input file."},
      {"surface", "Extraction of a closed, outward surface from a label map or grey image (VTK flying edges)."},
      {"slices", "Slice-stack input: 2D files named by a folder or pattern, stacked along z; thick slices interpolated."},
      {"contours", "Slice-contour input: closed polylines per slice joined into a surface through a signed distance field."},
      {"smooth", "Taubin lambda|mu smoothing, which removes voxel staircases without shrinking."},
      {"simplify", "The geometric mesh: the fewest triangles within a two-sided Hausdorff distance of the input."},
      {"metric", "The geometric metric: sizes from curvature within the Hausdorff tolerance, clamped, graded (METHOD.md §3)."},
      {"remesh", "The computational mesh: a unit mesh for the geometric (or given) metric over the G1 support (METHOD.md §5)."},
      {"volume", "Tetrahedra by TetGen, the surface kept exactly, one region per enclosed subdomain, labelled by the label that covers the most area of its boundary, the smaller label on a tie (labels that touch inside the object share one region)."},
      {"reconstruct", "Surface of a point-cloud input (CGAL): outliers, grid simplification, normals, reconstruction, repair, holes."},
      {"output", "Files written for each case, besides report.json."},
  };
  return list;
}

bool is_number_type(ValueType type) {
  return type == ValueType::kInteger || type == ValueType::kReal || type == ValueType::kIntegerList || type == ValueType::kRealList;
}
bool is_list_type(ValueType type) {
  return type == ValueType::kIntegerList || type == ValueType::kRealList || type == ValueType::kStringList;
}

std::string format_number(double value) {
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  // The shortest text that reads back as the same double: `validate` prints configs to be used
  // again, and six digits changed a tolerance of 0.0012345678.
  // Whole numbers as integers (100000, not the shorter 1e+05).
  char text[32];
  const auto end = value == std::trunc(value) && std::abs(value) < 1e15
                       ? std::to_chars(text, text + sizeof(text), static_cast<long long>(value)).ptr
                       : std::to_chars(text, text + sizeof(text), value).ptr;
  return std::string(text, end);
}

// "[a, b]", or "[a, inf)" when there is no upper bound: numbers must be finite, so `.inf` itself
// is refused (a range printed "[0, inf]" promised it).
std::string range_text(const KeyDescriptor& key) {
  return "[" + format_number(key.minimum) + ", " + format_number(key.maximum) + (std::isinf(key.maximum) ? ")" : "]");
}

std::string choices_text(const KeyDescriptor& key) {
  std::string text;
  for (std::size_t i = 0; i < key.choices.size(); ++i) text += (i ? ", " : "") + std::string(key.choices[i]);
  return text;
}

double parse_number(const KeyDescriptor& key, const std::string& text, bool integer, const std::string& where) {
  const std::string label = where + ": " + key.qualified_name();
  double value = 0.0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (integer) {
    std::int64_t parsed = 0;
    const auto result = std::from_chars(begin, end, parsed);
    if (result.ec != std::errc() || result.ptr != end) throw Error(label + ": expected an integer, got '" + text + "'");
    value = static_cast<double>(parsed);
  } else {
    const auto result = std::from_chars(begin, end, value);
    if (result.ec != std::errc() || result.ptr != end || !std::isfinite(value)) {
      throw Error(label + ": expected a number, got '" + text + "'");
    }
  }
  if (value < key.minimum || value > key.maximum) {
    throw Error(label + ": " + text + " is out of range " + range_text(key) +
                (key.unit.empty() ? "" : " " + std::string(key.unit)));
  }
  return value;
}

}  // namespace

std::string KeyDescriptor::qualified_name() const {
  return section.empty() ? std::string(name) : std::string(section) + "." + std::string(name);
}

namespace {
// The flag column: a flag written upper case is the subcommand's positional argument.
// The flag column of the docs: "-" marks a key with no flag (a config's own), a flag written
// with its dash a short option (-o), an upper-case one a positional argument.
std::string flag_text(const KeyDescriptor& key) {
  if (key.flag == "-") return "config only";
  if (!key.flag.empty() && key.flag.front() == '-') return "`" + std::string(key.flag) + "`";
  const bool positional = !key.flag.empty() && std::all_of(key.flag.begin(), key.flag.end(), [](char c) { return c >= 'A' && c <= 'Z'; });
  return positional ? std::string(key.flag) + " (positional)" : "`" + key.cli_flag() + "`";
}
}  // namespace

std::string KeyDescriptor::cli_flag() const {
  std::string text(flag.empty() ? name : flag);
  std::replace(text.begin(), text.end(), '_', '-');
  return "--" + text;
}

std::span<const KeyDescriptor> configuration_keys() { return table(); }
std::span<const SectionDescriptor> configuration_sections() { return sections(); }

std::vector<const KeyDescriptor*> section_keys(std::string_view section) {
  std::vector<const KeyDescriptor*> keys;
  for (const KeyDescriptor& key : table()) {
    if (key.section == section) keys.push_back(&key);
  }
  return keys;
}

const KeyDescriptor* find_key(std::string_view section, std::string_view name) {
  for (const KeyDescriptor& key : table()) {
    if (key.section == section && key.name == name) return &key;
  }
  return nullptr;
}

std::string_view type_name(ValueType type) {
  switch (type) {
    case ValueType::kBool: return "bool";
    case ValueType::kInteger: return "integer";
    case ValueType::kReal: return "number";
    case ValueType::kString: return "string";
    case ValueType::kPath: return "path";
    case ValueType::kEnum: return "choice";
    case ValueType::kIntegerList: return "list of integers";
    case ValueType::kRealList: return "list of numbers";
    case ValueType::kStringList: return "list of strings";
  }
  return "?";
}

std::string format_value(const Value& value) {
  struct Formatter {
    std::string operator()(std::monostate) const { return "(none)"; }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const { return format_number(d); }
    std::string operator()(const std::string& s) const { return s; }
    std::string operator()(const Integers& list) const {
      std::string text = "[";
      for (std::size_t i = 0; i < list.size(); ++i) text += (i ? ", " : "") + std::to_string(list[i]);
      return text + "]";
    }
    std::string operator()(const Reals& list) const {
      std::string text = "[";
      for (std::size_t i = 0; i < list.size(); ++i) text += (i ? ", " : "") + format_number(list[i]);
      return text + "]";
    }
    std::string operator()(const Strings& list) const {
      std::string text = "[";
      for (std::size_t i = 0; i < list.size(); ++i) text += (i ? ", " : "") + list[i];
      return text + "]";
    }
  };
  return std::visit(Formatter{}, value);
}

Value parse_scalar_text(const KeyDescriptor& key, const std::vector<std::string>& elements, const std::string& where) {
  const std::string label = where + ": " + key.qualified_name();
  if (!is_list_type(key.type) && elements.size() != 1) {
    throw Error(label + ": expected one " + std::string(type_name(key.type)) + ", got a list of " + std::to_string(elements.size()));
  }
  switch (key.type) {
    case ValueType::kBool: {
      const std::string& text = elements[0];
      if (text == "true" || text == "yes" || text == "on" || text == "1") return true;
      if (text == "false" || text == "no" || text == "off" || text == "0") return false;
      throw Error(label + ": expected true or false, got '" + text + "'");
    }
    case ValueType::kInteger:
      return static_cast<std::int64_t>(parse_number(key, elements[0], true, where));
    case ValueType::kReal:
      return parse_number(key, elements[0], false, where);
    case ValueType::kString:
    case ValueType::kPath:
      if (elements[0].empty()) throw Error(label + ": must not be empty");
      return elements[0];
    case ValueType::kEnum:
      if (std::find(key.choices.begin(), key.choices.end(), elements[0]) == key.choices.end()) {
        throw Error(label + ": '" + elements[0] + "' is not one of: " + choices_text(key));
      }
      return elements[0];
    case ValueType::kIntegerList: {
      Integers list;
      for (const std::string& text : elements) list.push_back(static_cast<std::int64_t>(parse_number(key, text, true, where)));
      if (list.empty()) throw Error(label + ": the list must not be empty");
      return list;
    }
    case ValueType::kRealList: {
      Reals list;
      for (const std::string& text : elements) list.push_back(parse_number(key, text, false, where));
      if (list.empty()) throw Error(label + ": the list must not be empty");
      return list;
    }
    case ValueType::kStringList: {
      for (const std::string& text : elements) {
        if (!key.choices.empty() && std::find(key.choices.begin(), key.choices.end(), text) == key.choices.end()) {
          throw Error(label + ": '" + text + "' is not one of: " + choices_text(key));
        }
      }
      return elements;
    }
  }
  throw Error(label + ": unsupported type");
}

std::string configuration_markdown() {
  std::ostringstream text;
  text << "# Configuration keys\n\n"
       << "Generated by `anatomesh config-docs` from the table in `pipeline/src/config_schema.cpp`;\n"
       << "a test fails when this page and the table disagree. Every key of a section is also a flag of\n"
       << "the matching one-shot subcommand (`--key-name`, `_` written `-`), or its positional argument\n"
       << "where the flag column says so.\n\n"
       << "A config is a YAML map of these keys (sections are nested maps). A batch lists cases under\n"
       << "`cases:`; keys outside `cases` are defaults for every case. Unknown keys, wrong types and\n"
       << "out-of-range values are errors that name the file, line and key, and so is a key given twice\n"
       << "in one map. Such an error in a case's own keys fails that case only: `run` reports it and runs\n"
       << "the others; in the keys outside `cases`, which every case shares, it fails the config.\n"
       << "A bool is true or false (yes/no, on/off and 1/0 are read too, as YAML 1.1 and command lines\n"
       << "write them); a quoted value (\"5\", 'true') is a string, refused where a number or a bool is asked.\n"
       << "`validate` prints each case's effective configuration as YAML that reads back the same.\n"
       << "A path (type path) is relative to the config file's folder; given as a flag of a one-shot\n"
       << "subcommand, to the current folder.\n";
  for (const SectionDescriptor& section : sections()) {
    text << "\n## " << (section.name.empty() ? "Top level" : "`" + std::string(section.name) + "`") << "\n\n"
         << section.help << "\n\n"
         << "| key | type | unit | default | range / choices | flag | meaning |\n"
         << "| --- | --- | --- | --- | --- | --- | --- |\n";
    for (const KeyDescriptor* key : section_keys(section.name)) {
      std::string range;
      if (!key->choices.empty()) {
        range = choices_text(*key);
      } else if (is_number_type(key->type)) {
        range = range_text(*key);
      }
      text << "| `" << key->qualified_name() << "` | " << type_name(key->type) << " | " << key->unit << " | "
           << (std::holds_alternative<std::monostate>(key->default_value) ? "" : "`" + format_value(key->default_value) + "`")
           << " | " << range << " | " << flag_text(*key) << " | " << key->help << " |\n";
    }
  }
  return text.str();
}

}  // namespace anatomesh::pipeline
