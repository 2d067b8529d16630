# Where attain's own files are, built and installed (io/models/installation.hpp): found
# from the program that runs, so nothing refers to the tree it was built in.
#   installed:  PREFIX/bin/attain[-mpi]
#               PREFIX/include/attain/{engine,models}/*.hpp   what model libraries compile against
#               PREFIX/share/attain/attain_plot.py, attain_plot/   `attain plot`
#               PREFIX/share/attain/{specs,examples}/         the README's problems
#               PREFIX/lib/cmake/attain/                      find_package(attain)
#   build tree: build/attain with build/include/attain and build/share/attain beside it, as
#               links into the sources made now (so edits are seen without a copy step).
include(CMakePackageConfigHelpers)

function(attain_build_tree_link link target)
  get_filename_component(parent ${link} DIRECTORY)
  file(MAKE_DIRECTORY ${parent})
  if(IS_SYMLINK ${link} OR EXISTS ${link})
    file(REMOVE ${link})
  endif()
  file(CREATE_LINK ${target} ${link} RESULT failed SYMBOLIC)
  if(failed)
    message(FATAL_ERROR "cannot link ${link} -> ${target}: ${failed}")
  endif()
endfunction()
attain_build_tree_link(${CMAKE_BINARY_DIR}/include/attain/engine ${PROJECT_SOURCE_DIR}/engine)
attain_build_tree_link(${CMAKE_BINARY_DIR}/include/attain/models ${PROJECT_SOURCE_DIR}/models)
attain_build_tree_link(${CMAKE_BINARY_DIR}/share/attain/attain_plot.py ${PROJECT_SOURCE_DIR}/io/plot/attain_plot.py)
attain_build_tree_link(${CMAKE_BINARY_DIR}/share/attain/attain_plot ${PROJECT_SOURCE_DIR}/io/plot/attain_plot)

set(ATTAIN_INSTALL_CMAKEDIR lib/cmake/attain)
set(programs attain)
if(TARGET attain-mpi)
  list(APPEND programs attain-mpi)
endif()
install(TARGETS ${programs} RUNTIME DESTINATION bin)
foreach(room engine models)
  install(DIRECTORY ${room}/ DESTINATION include/attain/${room} FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(FILES io/plot/attain_plot.py DESTINATION share/attain)
install(DIRECTORY io/plot/attain_plot DESTINATION share/attain FILES_MATCHING PATTERN "*.py")
install(DIRECTORY specs examples DESTINATION share/attain  # not what a developer built or ran there
        PATTERN "*.so" EXCLUDE PATTERN "*.log" EXCLUDE PATTERN "*.h5" EXCLUDE PATTERN "*.partial" EXCLUDE)
install(FILES README.md DESTINATION share/doc/attain)
install(DIRECTORY docs/ DESTINATION share/doc/attain FILES_MATCHING PATTERN "*.md")

configure_file(cmake/attainConfig.cmake.in ${CMAKE_BINARY_DIR}/generated/attainConfig.cmake @ONLY)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/generated/attainConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY ExactVersion)
install(FILES ${CMAKE_BINARY_DIR}/generated/attainConfig.cmake ${CMAKE_BINARY_DIR}/generated/attainConfigVersion.cmake
              ${CMAKE_BINARY_DIR}/generated/attainBuild.cmake
        DESTINATION ${ATTAIN_INSTALL_CMAKEDIR})

# `cpack -G DEB` in the build folder: a Debian package installing under /usr, its
# library dependencies computed by dpkg-shlibdeps, the rest named: the compiler and
# Eigen (inline models and build-model compile against them), matplotlib and h5py
# (attain plot runs /usr/bin/python3).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME attain)
set(CPACK_PACKAGE_VENDOR "attain")
set(CPACK_PACKAGE_CONTACT "attain developers <attain@invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "time-optimal control and multi-start identification for ODE systems")
set(CPACK_PACKAGE_DESCRIPTION
    "attain solves minimum-time problems by terminal problems over a grid of final times (Sellami 1988), "
    "certifies tau* by switching-time polishing, and runs multi-start parameter identification, on threads "
    "and MPI ranks, every result in HDF5.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# The compiler attain was built with, exactly: model libraries must match its __VERSION__
# (models/plugin_loader.cpp), and attain runs it by its versioned name (io/CMakeLists.txt).
string(REGEX MATCH "^[0-9]+" ATTAIN_CXX_MAJOR "${CMAKE_CXX_COMPILER_VERSION}")
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "g++-${ATTAIN_CXX_MAJOR}, libeigen3-dev (>= 3.4), python3, python3-h5py, python3-matplotlib, python3-numpy")
include(CPack)
