# io: file formats in and out, and the GNSS value types they carry. Subfolders
# per format (rinex, ubx, rtcm3, sp3, csv, json), byte streams, outputs; the
# figure writer in plot/ is a target of its own.
dualheading_add_library(io EXCLUDE_DIRS plot)
find_package(nlohmann_json 3 REQUIRED)
# Header-only and used only inside scenario_json.cpp: BUILD_INTERFACE keeps it
# out of the installed package's link interface (consumers need not have it).
target_link_libraries(dualheading_io PUBLIC Eigen3::Eigen
  PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
add_subdirectory(plot)
