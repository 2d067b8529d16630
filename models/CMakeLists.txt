add_library(attain_models registry.cpp)
target_link_libraries(attain_models PUBLIC attain_engine)
