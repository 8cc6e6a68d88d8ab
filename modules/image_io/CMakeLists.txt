# Image reading and writing through ITK; the only module that sees ITK.
# ITK is found here, not at the top level, because include(${ITK_USE_FILE}) adds
# /usr/include/ITK-5.2 to every target of the directory, and its DICOMParser headers
# shadow VTK's. The same file registers the IO factories (without it reading fails at
# run time with "no registered IO factories").
find_package(ITK 5.2 REQUIRED COMPONENTS
  ITKCommon ITKIOImageBase ITKIONIFTI ITKIOMeta ITKIONRRD ITKIOGDCM ITKIOVTK ITKImageIntensity
  ITKIOPNG ITKIOTIFF ITKIOJPEG ITKIOBMP)
include(${ITK_USE_FILE})
find_package(ZLIB REQUIRED)

add_library(anatomesh_image_io
  src/image_io.cpp
  src/dicom_series.cpp
  src/legacy_vtk.cpp
  src/image_io_support.cpp
  src/meta_compressed.cpp
  src/nifti_length.cpp
  src/png_check.cpp
  src/slice_stack.cpp)
target_include_directories(anatomesh_image_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# GDCM's own headers (gdcm::Trace, to keep it quiet) come with ITK's GDCM module.
target_include_directories(anatomesh_image_io SYSTEM PRIVATE ${ITKGDCM_INCLUDE_DIRS})
target_link_libraries(anatomesh_image_io
  PUBLIC anatomesh_core
  PRIVATE anatomesh_warnings ${ITK_LIBRARIES} gdcmCommon ZLIB::ZLIB)
