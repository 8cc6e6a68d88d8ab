# Point-cloud reading, reconstruction on synthetic and real scans, and the bad inputs.
anatomesh_add_test(reconstruction_tests
  SOURCES point_cloud_io_test.cpp reconstruct_test.cpp real_scans_test.cpp
  LIBRARIES anatomesh_reconstruction anatomesh_verification anatomesh_mesh_io)
