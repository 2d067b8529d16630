# attain._core, the Python module's engine (python/core.cpp): the CLI's commands in a
# shared module. Built by `pip install .` (setup.py configures -DATTAIN_PYTHON=ON): every
# library it links must be position-independent, and the third-party ones shared.
if(ATTAIN_STATIC_LIBS OR NOT CMAKE_POSITION_INDEPENDENT_CODE)
  message(FATAL_ERROR "ATTAIN_PYTHON needs -DATTAIN_STATIC_LIBS=OFF -DCMAKE_POSITION_INDEPENDENT_CODE=ON "
                      "(a shared module cannot hold Debian's static archives); setup.py sets both")
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)  # Debian's pybind11-dev
pybind11_add_module(attain_python MODULE core.cpp)
set_target_properties(attain_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/attain)
target_link_libraries(attain_python PRIVATE attain_io attain_single_process)
