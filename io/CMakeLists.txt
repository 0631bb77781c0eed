# io: file formats in and out, and the GNSS value types they carry.
dualheading_add_library(io)
target_link_libraries(dualheading_io PUBLIC Eigen3::Eigen)
