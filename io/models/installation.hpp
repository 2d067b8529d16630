// Where this attain's own files are, found from the program (or the Python module) that
// runs, never from the tree it was built in: an installation can be moved, and a build
// tree deleted.
//
//   installed (cmake --install, the .deb):  PREFIX/bin/attain
//                                           PREFIX/include/attain/{engine,models}/
//                                           PREFIX/share/attain/attain_plot.py (+ its package)
//   a build tree:                           build/attain
//                                           build/include/attain/{engine,models} -> the sources
//                                           build/share/attain/attain_plot.py    -> the sources
//   the Python module:                      site-packages/attain/_core*.so
//                                           site-packages/attain/include/attain/...
// The build tree's links are made at configure time (CMakeLists.txt), so a build tree is
// laid out like the Python package: the files beside the code, under include/ and share/.
#pragma once

#include <filesystem>
#include <string>

namespace attain::installation {

// The folder of the file this code was linked into: the program, or the shared module
// that holds it (dladdr), with links resolved.
std::filesystem::path code_folder();

// The headers model libraries are compiled against (the folder that holds engine/ and
// models/): $ATTAIN_INCLUDE_DIR, else CODE/include/attain (a build tree, the Python
// package), else CODE/../include/attain (installed).
// InputError naming the places looked at when none holds them.
std::filesystem::path headers();

// The plot script: $ATTAIN_PLOT_SCRIPT, else CODE/share/attain/attain_plot.py, else
// CODE/../share/attain/attain_plot.py. InputError naming the places when none holds it.
std::filesystem::path plot_script();

}  // namespace attain::installation
