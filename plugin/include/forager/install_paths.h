// Where forager's files lie, found from where libforager_plugin.so itself lies, so that the
// build tree, `cmake --install build --prefix P`, the forager-sim package and an unpacked copy
// of it all work alike, wherever they are:
//
//   <libdir>/libforager_plugin.so       this library
//   <libdir>/libforager_priority.so     the default controller
//   <libdir>/../share/forager/models/   the scenes, params/, operator/, textures/, testing/
//
// In the build tree <libdir> is build/lib and build/share/forager/models is a link to the
// source tree's models/ (made when CMake configures); installed, <libdir> is P/lib.
#ifndef FORAGER_INSTALL_PATHS_H_
#define FORAGER_INSTALL_PATHS_H_

#include <string>

namespace forager {

// The folder holding libforager_plugin.so, absolute, without a trailing slash.
std::string PluginLibraryDir();

// <libdir>/../share/forager, normalised (no "..").
std::string DataDir();

// $FORAGER_CONTROLLER when set and not empty, else <libdir>/libforager_priority.so. What the
// World loads when WorldOptions::controller_path is empty, whichever program hosts it.
std::string DefaultControllerPath();

// A scene named on a command line or in a test: `path` itself when it exists; otherwise, for a
// relative path, the first of DataDir()/path and DataDir()/models/path that exists (so
// `models/thesis_hsi.xml` and `thesis_hsi.xml` find the installed scene from any folder);
// otherwise `path` unchanged, for the caller's "no such file" message.
std::string FindScene(const std::string& path);

}  // namespace forager

#endif  // FORAGER_INSTALL_PATHS_H_
