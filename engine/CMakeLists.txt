add_library(attain_engine
  model/model_info.cpp
  model/model.cpp
  validate.cpp
  integrators/rk4.cpp
  problems/terminal_problem.cpp
)
target_include_directories(attain_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(attain_engine PUBLIC Eigen3::Eigen)
