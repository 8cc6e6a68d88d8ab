# The PNG tests compose their files with zlib (palette slices, chunks with their checksums).
find_package(ZLIB REQUIRED)
anatomesh_add_test(image_io_tests SOURCES image_io_test.cpp slice_stack_test.cpp LIBRARIES anatomesh_image_io ZLIB::ZLIB)
