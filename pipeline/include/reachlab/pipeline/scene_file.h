// Scene files (JSON, see docs/scene-format.md), STL/OBJ mesh loading, and the built-in scenes
// that reproduce the paper's collision experiments (behind-cube, side-box) plus a workbench.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "reachlab/ik/scene.h"

namespace reachlab::pipeline {

// A scene or mesh file that cannot be used. The message names the file, the field (as a JSON
// path such as obstacles[2].size[1]) or line, and what was expected.
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Parses scene JSON. `origin` names the text in messages (usually the file path); relative mesh
// paths are resolved against `base_dir`.
ik::Scene parseScene(const std::string& json_text, const std::string& origin, const std::string& base_dir);
ik::Scene readSceneFile(const std::string& path);

// Writes the scene as JSON (meshes by their mesh_file path, as read).
std::string sceneToJson(const ik::Scene& scene);
void writeSceneFile(const ik::Scene& scene, const std::string& path);

// Binary or ASCII STL, or Wavefront OBJ (by extension, case-insensitive), coordinates × scale.
ik::TriangleMesh readMeshFile(const std::string& path, double scale = 1.0);

std::vector<std::string> builtinSceneNames();
std::optional<ik::Scene> builtinScene(std::string_view name);

// A built-in scene by name, else a scene file by path. Throws SceneError listing the built-in
// names when the argument is neither.
ik::Scene loadScene(const std::string& name_or_file);

}  // namespace reachlab::pipeline
