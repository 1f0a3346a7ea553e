// Scene files: built-in scenes load and round-trip, bad files name the field at fault, and
// STL (binary and ASCII) and OBJ meshes load with clear errors.
#include "reachlab/pipeline/scene/scene_file.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "reachlab/ik/collision.h"
#include "support/test_paths.h"

namespace reachlab::pipeline {
namespace {

namespace fs = std::filesystem;

fs::path tempDir() {
  const fs::path dir =
      test::processTempDir("scene_test") / ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::create_directories(dir);
  return dir;
}

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// The message of the SceneError thrown by parsing `text`, or "" when it parsed.
std::string parseError(const std::string& text) {
  try {
    parseScene(text, "test.json", "");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

const char* kValid = R"({
  "reachlab_scene": 1,
  "name": "cell",
  "obstacles": [
    {"name": "crate", "type": "box", "position": [0.5, 0.1, 0.4], "rpy_deg": [0, 0, 30], "size": [0.4, 0.3, 0.8]}
  ],
  "targets": [{"name": "button", "position": [0.4, -0.2, 1.1], "radius": 0.02}]
})";

TEST(SceneFile, ParsesAValidScene) {
  const ik::Scene scene = parseScene(kValid, "test.json", "");
  EXPECT_EQ(scene.name, "cell");
  ASSERT_EQ(scene.obstacles.size(), 1u);
  EXPECT_EQ(scene.obstacles[0].name, "crate");
  EXPECT_NEAR((scene.obstacles[0].size - Eigen::Vector3d(0.4, 0.3, 0.8)).norm(), 0.0, 1e-15);
  EXPECT_NEAR(scene.obstacles[0].orientation_W.angularDistance(
                  Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitZ()))),
              0.0, 1e-12);
  ASSERT_EQ(scene.targets.size(), 1u);
  EXPECT_DOUBLE_EQ(scene.targets[0].radius, 0.02);
}

TEST(SceneFile, ErrorsNameTheFieldAndTheProblem) {
  auto with = [](const std::string& from, const std::string& to) {
    std::string s = kValid;
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  struct Case {
    std::string text;
    std::vector<std::string> expected;  // all must appear in the message
  };
  const std::vector<Case> cases = {
      {with("[0.4, 0.3, 0.8]", "[0.4, -0.3, 0.8]"),
       {"test.json", "obstacles[0].size[1]", "-0.3", "out of range"}},
      {with("\"box\"", "\"cylinder\""),
       {"obstacles[0].type", "unknown obstacle type 'cylinder'", "box", "mesh"}},
      {with("\"position\": [0.5, 0.1, 0.4], ", ""), {"obstacles[0].position", "missing"}},
      {with("\"name\": \"cell\",", ""), {"name: missing"}},
      {with("\"radius\": 0.02", "\"radius\": \"small\""), {"targets[0].radius", "expected a number"}},
      {with("[0.4, -0.2, 1.1]", "[0.4, -0.2]"), {"targets[0].position", "array of 3 numbers"}},
      {with("\"size\"", "\"sise\""), {"obstacles[0].sise", "unknown field"}},
      {with("\"reachlab_scene\": 1", "\"reachlab_scene\": 2"), {"reachlab_scene", "version 2"}},
      {with("\"crate\"", "\"\""), {"obstacles[0].name", "empty"}},
      {"{\"reachlab_scene\": 1, \"name\": \"x\", \"obstacles\": {}}", {"obstacles", "expected an array"}},
      {"{not json", {"test.json", "not valid JSON"}},
      // Found by fuzz_scene: a number beyond double's range escaped as nlohmann's out_of_range.
      {with("[0.4, 0.3, 0.8]", "[0.4, 1e811, 0.8]"), {"test.json", "not valid JSON", "1e811"}},
  };
  for (const Case& c : cases) {
    const std::string message = parseError(c.text);
    ASSERT_FALSE(message.empty()) << "accepted:\n" << c.text;
    for (const auto& e : c.expected)
      EXPECT_NE(message.find(e), std::string::npos) << message << "\n  lacks: " << e;
  }
}

TEST(SceneFile, DuplicateNamesAreRejected) {
  const std::string text = R"({"reachlab_scene": 1, "name": "d", "obstacles": [
    {"name": "a", "type": "box", "position": [0,0,0], "size": [1,1,1]},
    {"name": "a", "type": "box", "position": [2,0,0], "size": [1,1,1]}]})";
  const std::string message = parseError(text);
  EXPECT_NE(message.find("obstacles[1].name"), std::string::npos) << message;
  EXPECT_NE(message.find("used twice"), std::string::npos) << message;
}

TEST(SceneFile, BuiltinScenesLoadAndRoundTripThroughAFile) {
  const fs::path dir = tempDir();
  for (const std::string& name : builtinSceneNames()) {
    const ik::Scene scene = loadScene(name);
    EXPECT_EQ(scene.name, name);
    EXPECT_FALSE(scene.obstacles.empty()) << name;
    EXPECT_NO_THROW(ik::CollisionWorld{scene}) << name;
    const fs::path file = dir / (name + ".json");
    writeSceneFile(scene, file.string());
    const ik::Scene back = loadScene(file.string());
    ASSERT_EQ(back.obstacles.size(), scene.obstacles.size());
    ASSERT_EQ(back.targets.size(), scene.targets.size());
    for (std::size_t i = 0; i < scene.obstacles.size(); ++i) {
      EXPECT_EQ(back.obstacles[i].name, scene.obstacles[i].name);
      EXPECT_LT((back.obstacles[i].position_W - scene.obstacles[i].position_W).norm(), 1e-12);
      EXPECT_LT((back.obstacles[i].size - scene.obstacles[i].size).norm(), 1e-12);
      EXPECT_LT(back.obstacles[i].orientation_W.angularDistance(scene.obstacles[i].orientation_W), 1e-9);
    }
    for (std::size_t i = 0; i < scene.targets.size(); ++i) {
      EXPECT_EQ(back.targets[i].name, scene.targets[i].name);
      EXPECT_LT((back.targets[i].position_W - scene.targets[i].position_W).norm(), 1e-12);
    }
  }
  EXPECT_EQ(loadScene("workbench").targets.size(), 4u);
  try {
    loadScene("no-such-scene");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("behind-cube"), std::string::npos) << e.what();
  }
}

// A unit tetrahedron written in each mesh format.
const std::array<Eigen::Vector3d, 4> kTetra = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0),
                                               Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1)};
const std::array<std::array<int, 3>, 4> kFaces = {{{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}};

void writeBinaryStl(const fs::path& path, const std::string& header) {
  std::string data(80, '\0');
  std::memcpy(data.data(), header.data(), std::min<std::size_t>(80, header.size()));
  const std::uint32_t count = kFaces.size();
  data.append(reinterpret_cast<const char*>(&count), 4);
  for (const auto& f : kFaces) {
    float record[12] = {0, 0, 0};
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) record[3 + 3 * k + c] = float(kTetra[f[k]][c]);
    data.append(reinterpret_cast<const char*>(record), 48);
    data.append(2, '\0');
  }
  writeText(path, data);
}

TEST(MeshFile, BinaryAndAsciiStlAndObjGiveTheSameSurface) {
  const fs::path dir = tempDir();
  writeBinaryStl(dir / "tetra_bin.stl", "solid but binary");  // header starting with "solid" on purpose
  std::string ascii = "solid tetra\n";
  for (const auto& f : kFaces) {
    ascii += " facet normal 0 0 0\n  outer loop\n";
    for (int k : f)
      ascii += "   vertex " + std::to_string(kTetra[k].x()) + " " + std::to_string(kTetra[k].y()) + " " +
               std::to_string(kTetra[k].z()) + "\n";
    ascii += "  endloop\n endfacet\n";
  }
  ascii += "endsolid tetra\n";
  writeText(dir / "tetra_ascii.STL", ascii);
  writeText(dir / "tetra.obj",
            "# tetrahedron\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 1\nf 1//1 3//1 2//1\nf 1/1 2/1 4/1\nf "
            "-4 -1 -2\n"
            "f 2 3 4\n");
  for (const char* name : {"tetra_bin.stl", "tetra_ascii.STL", "tetra.obj"}) {
    const ik::TriangleMesh mesh = readMeshFile((dir / name).string(), 0.5);
    ASSERT_EQ(mesh.triangles.size(), 4u) << name;
    // Same surface: the distance of a probe sphere is the same for every format.
    ik::Scene scene;
    ik::Obstacle o;
    o.name = name;
    o.shape = ik::ObstacleShape::Mesh;
    o.mesh = std::make_shared<ik::TriangleMesh>(mesh);
    scene.obstacles.push_back(o);
    ik::CollisionWorld world(scene);
    const Eigen::Vector3d p(1.0, 1.0, 1.0);
    // Nearest point of the scaled tetrahedron to (1,1,1) is the centre of its slanted face.
    const double expected = (p - Eigen::Vector3d::Constant(0.5 / 3.0)).norm() - 0.1;
    EXPECT_NEAR(world.signedDistance(ik::Capsule{p, p, 0.1}, 0), expected, 1e-6) << name;
  }
}

TEST(MeshFile, BadMeshFilesSayWhatAndWhere) {
  const fs::path dir = tempDir();
  auto message = [](const fs::path& path) {
    try {
      readMeshFile(path.string());
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  writeText(dir / "bad_index.obj", "v 0 0 0\nv 1 0 0\nf 1 2 7\n");
  EXPECT_NE(message(dir / "bad_index.obj").find("bad_index.obj:3"), std::string::npos)
      << message(dir / "bad_index.obj");
  writeText(dir / "bad_vertex.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n");
  EXPECT_NE(message(dir / "bad_vertex.stl").find("bad_vertex.stl:4"), std::string::npos);
  writeText(dir / "junk.stl", std::string(100, 'x'));
  EXPECT_NE(message(dir / "junk.stl").find("neither a binary STL"), std::string::npos);
  writeText(dir / "empty.obj", "v 0 0 0\n");
  EXPECT_NE(message(dir / "empty.obj").find("no triangles"), std::string::npos);
  EXPECT_NE(message(dir / "mesh.ply").find("unsupported mesh format"), std::string::npos);
  EXPECT_NE(message(dir / "missing.stl").find("cannot open"), std::string::npos);
  writeText(dir / "huge.obj", "v 0 0 0\nv 5000 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_NE(message(dir / "huge.obj").find("scale"), std::string::npos);
}

TEST(SceneFile, MeshObstaclesResolveRelativeToTheSceneFile) {
  const fs::path dir = tempDir();
  fs::create_directories(dir / "meshes");
  writeBinaryStl(dir / "meshes" / "fixture.stl", "fixture");
  writeText(dir / "scene.json", R"({"reachlab_scene": 1, "name": "m", "obstacles": [
    {"name": "fixture", "type": "mesh", "file": "meshes/fixture.stl", "position": [0.3, 0, 1], "scale": 0.2}]})");
  const ik::Scene scene = readSceneFile((dir / "scene.json").string());
  ASSERT_EQ(scene.obstacles.size(), 1u);
  ASSERT_TRUE(scene.obstacles[0].mesh);
  EXPECT_EQ(scene.obstacles[0].mesh->triangles.size(), 4u);
  EXPECT_DOUBLE_EQ(scene.obstacles[0].mesh->vertices[1].norm() + scene.obstacles[0].mesh->vertices[2].norm() +
                       scene.obstacles[0].mesh->vertices[0].norm(),
                   0.4);
  // Written back, the mesh keeps its relative path and scale and loads again.
  writeSceneFile(scene, (dir / "copy.json").string());
  EXPECT_EQ(readSceneFile((dir / "copy.json").string()).obstacles[0].mesh_file, "meshes/fixture.stl");
  // A missing mesh names the obstacle's file field and the path.
  writeText(dir / "broken.json", R"({"reachlab_scene": 1, "name": "m", "obstacles": [
    {"name": "fixture", "type": "mesh", "file": "meshes/nothere.stl", "position": [0, 0, 0]}]})");
  try {
    readSceneFile((dir / "broken.json").string());
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("obstacles[0].file"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("nothere.stl"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace reachlab::pipeline
