// The editor's scene-file operations: mesh paths absolute after loading and relative after
// saving next to the meshes, unusable scenes refused with the file named, unique names.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "reachlab/pipeline/scene/scene_file.h"
#include "support/test_paths.h"

namespace reachlab::pipeline {
namespace {

namespace fs = std::filesystem;

fs::path tempDir() {
  const fs::path dir =
      test::processTempDir("scene_editing") / ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::create_directories(dir);
  return dir;
}

// A vertical 1 m square as an ASCII STL: two triangles.
void writeWallStl(const fs::path& path) {
  std::ofstream(path) << "solid wall\n"
                         " facet normal 1 0 0\n  outer loop\n"
                         "   vertex 0 -0.5 0.8\n   vertex 0 0.5 0.8\n   vertex 0 0.5 1.8\n"
                         "  endloop\n endfacet\n"
                         " facet normal 1 0 0\n  outer loop\n"
                         "   vertex 0 -0.5 0.8\n   vertex 0 0.5 1.8\n   vertex 0 -0.5 1.8\n"
                         "  endloop\n endfacet\n"
                         "endsolid wall\n";
}

TEST(SceneEditing, AMeshObstacleIsNamedAfterItsFileAndKeepsItsAbsolutePath) {
  const fs::path dir = tempDir();
  writeWallStl(dir / "wall.stl");
  ik::Scene scene;
  const ik::Obstacle first = meshObstacleForEditing((dir / "wall.stl").string(), 1.0, scene);
  EXPECT_EQ(first.name, "wall");
  EXPECT_EQ(first.shape, ik::ObstacleShape::Mesh);
  EXPECT_TRUE(fs::path(first.mesh_file).is_absolute());
  ASSERT_TRUE(first.mesh);
  EXPECT_EQ(first.mesh->triangles.size(), 2u);
  scene.obstacles.push_back(first);
  EXPECT_EQ(meshObstacleForEditing((dir / "wall.stl").string(), 1.0, scene).name, "wall 2");
}

TEST(SceneEditing, SavedNextToItsMeshTheSceneRefersToItRelativelyAndLoadsFromElsewhere) {
  const fs::path dir = tempDir();
  fs::create_directories(dir / "meshes");
  writeWallStl(dir / "meshes" / "wall.stl");
  ik::Scene scene;
  scene.obstacles.push_back(meshObstacleForEditing((dir / "meshes" / "wall.stl").string(), 1.0, scene));
  const ik::Scene saved = saveSceneForEditing(scene, (dir / "bench.json").string());
  EXPECT_EQ(saved.name, "bench");  // an unnamed scene is named after its file
  EXPECT_EQ(saved.obstacles[0].mesh_file, "meshes/wall.stl");
  // Loaded again from another working directory: the path is absolute again, and the mesh is read.
  const fs::path cwd = fs::current_path();
  fs::current_path(fs::temp_directory_path());
  const ik::Scene loaded = loadSceneForEditing((dir / "bench.json").string());
  fs::current_path(cwd);
  ASSERT_EQ(loaded.obstacles.size(), 1u);
  EXPECT_TRUE(fs::path(loaded.obstacles[0].mesh_file).is_absolute());
  EXPECT_TRUE(fs::equivalent(loaded.obstacles[0].mesh_file, dir / "meshes" / "wall.stl"));
  ASSERT_TRUE(loaded.obstacles[0].mesh);
  EXPECT_EQ(loaded.obstacles[0].mesh->triangles.size(), 2u);
}

TEST(SceneEditing, AMeshOutsideTheSceneFolderKeepsItsAbsolutePath) {
  const fs::path dir = tempDir();
  fs::create_directories(dir / "scenes");
  writeWallStl(dir / "wall.stl");
  ik::Scene scene;
  scene.obstacles.push_back(meshObstacleForEditing((dir / "wall.stl").string(), 1.0, scene));
  const ik::Scene saved = saveSceneForEditing(scene, (dir / "scenes" / "s.json").string());
  EXPECT_TRUE(fs::path(saved.obstacles[0].mesh_file).is_absolute()) << saved.obstacles[0].mesh_file;
}

TEST(SceneEditing, ASceneTheLoaderWouldRejectIsNotWritten) {
  const fs::path dir = tempDir();
  ik::Scene scene;
  ik::Obstacle box;
  box.name = "twice";
  scene.obstacles = {box, box};
  try {
    saveSceneForEditing(scene, (dir / "bad.json").string());
    FAIL() << "two obstacles of one name were written";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("used twice"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "bad.json"));
}

TEST(SceneEditing, AnUnusableSceneIsRefusedNamingTheFile) {
  ik::Scene scene;
  ik::Obstacle flat;
  flat.name = "flat";
  flat.size = Eigen::Vector3d(0.0, 0.3, 0.3);  // no volume: the collision world refuses it
  scene.obstacles.push_back(flat);
  try {
    checkSceneUsable(scene, "desk.json");
    FAIL() << "a box without volume was accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("desk.json: ", 0), 0u) << e.what();
  }
}

TEST(SceneEditing, UniqueNamesCountUpFromTwo) {
  ik::Scene scene;
  EXPECT_EQ(uniqueObstacleName(scene, "box"), "box");
  ik::Obstacle o;
  o.name = "box";
  scene.obstacles.push_back(o);
  o.name = "box 2";
  scene.obstacles.push_back(o);
  EXPECT_EQ(uniqueObstacleName(scene, "box"), "box 3");
  scene.targets.push_back({"shelf", Eigen::Vector3d::Zero(), 0.03});
  EXPECT_EQ(uniqueTargetName(scene, "shelf"), "shelf 2");
  EXPECT_EQ(uniqueTargetName(scene, "bin"), "bin");
}

}  // namespace
}  // namespace reachlab::pipeline
