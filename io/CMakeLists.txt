add_library(attain_io
  cli/commands_models.cpp
  cli/commands_simulate.cpp
  cli/parse_util.cpp
)
target_include_directories(attain_io PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(attain_io PUBLIC attain_models CLI11::CLI11 toml11::toml11
  nlohmann_json::nlohmann_json HDF5::HDF5 OpenMP::OpenMP_CXX)
add_dependencies(attain_io attain_version_header)

add_executable(attain cli/main.cpp)
target_link_libraries(attain PRIVATE attain_io)
