add_library(attain_models registry.cpp plugin_loader.cpp model_check.cpp inline/expression.cpp inline/codegen.cpp
  inline/observables.cpp)
attain_include_root(attain_models models)
target_link_libraries(attain_models PUBLIC attain_engine PRIVATE ${CMAKE_DL_LIBS})
