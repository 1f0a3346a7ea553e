// Capsule–box and capsule–mesh distances against brute-force sampling, distance signs, the
// per-frame query against pair-by-pair distances, and the query's allocation-free promise.
#include "reachlab/ik/collision.h"

#include <gtest/gtest.h>

#include <random>

#include "reachlab/ik/skeleton.h"
#include "support/allocation_counter.h"

namespace reachlab::ik {
namespace {

// Exact signed distance of a point to a box in the box frame (the usual SDF formula).
double pointBoxSignedDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& h) {
  const Eigen::Vector3d q = p.cwiseAbs() - h;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

// Brute force: the capsule's signed distance is the minimum over its axis of the box SDF
// minus the radius; sample the axis densely. The SDF is 1-Lipschitz, so the sampled minimum
// exceeds the true one by at most half the sample spacing.
double bruteCapsuleBox(const Capsule& c, const Eigen::Vector3d& centre, const Eigen::Matrix3d& R,
                       const Eigen::Vector3d& h, int samples) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < samples; ++i) {
    const double t = samples == 1 ? 0.0 : double(i) / (samples - 1);
    const Eigen::Vector3d p = R.transpose() * (c.a + t * (c.b - c.a) - centre);
    best = std::min(best, pointBoxSignedDistance(p, h));
  }
  return best - c.radius;
}

Eigen::Matrix3d randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

TEST(CapsuleBoxDistance, MatchesBruteForceSamplingOverRandomCases) {
  std::mt19937 rng(20261212);
  std::uniform_real_distribution<double> size(0.05, 1.0), coord(-1.0, 1.0), radius(0.0, 0.2), unit(0.0, 1.0);
  constexpr int kSamples = 4001;
  int penetrating = 0, separated = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Eigen::Vector3d centre(coord(rng), coord(rng), coord(rng));
    const Eigen::Matrix3d R = trial % 5 == 0 ? Eigen::Matrix3d::Identity() : randomRotation(rng);
    const Eigen::Vector3d h(size(rng), size(rng), size(rng));
    Capsule c;
    c.a = centre + Eigen::Vector3d(coord(rng), coord(rng), coord(rng));
    c.b = centre + Eigen::Vector3d(coord(rng), coord(rng), coord(rng));
    if (trial % 7 == 0) c.b = c.a;  // sphere
    if (trial % 11 == 0) {          // axis-parallel in the box frame: zero direction components
      const Eigen::Vector3d a_B = R.transpose() * (c.a - centre);
      Eigen::Vector3d b_B = a_B;
      b_B[trial % 3] += 1.5 * (unit(rng) - 0.5);
      c.b = centre + R * b_B;
    }
    c.radius = radius(rng);
    double t = -1.0;
    const double exact = capsuleBoxSignedDistance(c, centre, R, h, &t);
    const double brute = bruteCapsuleBox(c, centre, R, h, kSamples);
    const double spacing = (c.b - c.a).norm() / (kSamples - 1);
    ASSERT_LE(exact, brute + 1e-9) << "trial " << trial;
    ASSERT_GE(exact, brute - 0.5 * spacing - 1e-9) << "trial " << trial;
    ASSERT_GE(t, 0.0);
    ASSERT_LE(t, 1.0);
    // The reported parameter is where the distance is attained.
    const Eigen::Vector3d at = R.transpose() * (c.a + t * (c.b - c.a) - centre);
    ASSERT_NEAR(pointBoxSignedDistance(at, h) - c.radius, exact, 1e-9) << "trial " << trial;
    (exact < 0.0 ? penetrating : separated)++;
  }
  // Both regimes must be exercised for the property to mean anything.
  EXPECT_GT(penetrating, 300);
  EXPECT_GT(separated, 300);
}

TriangleMesh boxMesh(const Eigen::Vector3d& h) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

// Brute force for a mesh surface: sample each triangle on a barycentric grid and the axis
// densely; the minimum pair distance overestimates the true one by at most the grid spacings.
double bruteAxisMeshDistance(const Capsule& c, const TriangleMesh& m, const Eigen::Matrix3d& R,
                             const Eigen::Vector3d& p, int grid, int axis_samples, double& slack) {
  std::vector<Eigen::Vector3d> points;
  double max_edge = 0.0;
  for (const auto& tri : m.triangles) {
    const Eigen::Vector3d v0 = R * m.vertices[tri[0]] + p, v1 = R * m.vertices[tri[1]] + p,
                          v2 = R * m.vertices[tri[2]] + p;
    max_edge = std::max({max_edge, (v1 - v0).norm(), (v2 - v1).norm(), (v0 - v2).norm()});
    for (int i = 0; i <= grid; ++i)
      for (int j = 0; i + j <= grid; ++j)
        points.push_back(v0 + (v1 - v0) * (double(i) / grid) + (v2 - v0) * (double(j) / grid));
  }
  double best = std::numeric_limits<double>::infinity();
  for (int s = 0; s < axis_samples; ++s) {
    const Eigen::Vector3d q = c.a + (c.b - c.a) * (double(s) / (axis_samples - 1));
    for (const auto& x : points) best = std::min(best, (x - q).squaredNorm());
  }
  slack = max_edge / grid + 0.5 * (c.b - c.a).norm() / (axis_samples - 1);
  return std::sqrt(best);
}

TEST(CapsuleMeshDistance, MatchesBruteForceSamplingOverRandomCases) {
  std::mt19937 rng(88);
  std::uniform_real_distribution<double> coord(-0.6, 0.6), size(0.05, 0.3), radius(0.0, 0.1), unit(0, 1);
  int touching = 0, separated = 0;
  for (int trial = 0; trial < 150; ++trial) {
    TriangleMesh mesh;
    if (trial % 2 == 0) {
      mesh = boxMesh(Eigen::Vector3d(size(rng), size(rng), size(rng)));
    } else {  // a random triangle soup
      for (int k = 0; k < 6; ++k) {
        for (int v = 0; v < 3; ++v)
          mesh.vertices.emplace_back(coord(rng) * 0.5, coord(rng) * 0.5, coord(rng) * 0.5);
        mesh.triangles.push_back({3 * k, 3 * k + 1, 3 * k + 2});
      }
    }
    Obstacle obstacle;
    obstacle.name = "mesh";
    obstacle.shape = ObstacleShape::Mesh;
    obstacle.position_W = Eigen::Vector3d(coord(rng), coord(rng), 1.0 + coord(rng));
    obstacle.orientation_W = Eigen::Quaterniond(randomRotation(rng));
    obstacle.mesh = std::make_shared<TriangleMesh>(mesh);
    Scene scene;
    scene.obstacles.push_back(obstacle);
    CollisionWorld world(scene);
    Capsule c;
    c.a = obstacle.position_W + Eigen::Vector3d(coord(rng), coord(rng), coord(rng));
    c.b = obstacle.position_W + Eigen::Vector3d(coord(rng), coord(rng), coord(rng));
    c.radius = radius(rng);
    double slack = 0.0;
    const double brute = bruteAxisMeshDistance(c, mesh, obstacle.orientation_W.toRotationMatrix(),
                                               obstacle.position_W, 40, 400, slack);
    const double exact = world.signedDistance(c, 0);
    // Contact (axis within the radius) is reported as −depth, bounded by the radius.
    ASSERT_LE(exact + c.radius, brute + 1e-6) << "trial " << trial;
    ASSERT_GE(exact + c.radius, brute - slack - 1e-6) << "trial " << trial;
    ASSERT_GE(exact, -c.radius - 1e-9);
    (exact < 0.0 ? touching : separated)++;
  }
  EXPECT_GT(touching, 10);
  EXPECT_GT(separated, 10);
}

TEST(ObstacleDistance, SignsArePositiveOutsideAndNegativeWhenPenetrating) {
  Scene scene;
  Obstacle box;
  box.name = "box";
  box.position_W = Eigen::Vector3d(1.0, 0.0, 0.5);
  box.size = Eigen::Vector3d(0.4, 0.6, 0.8);  // half 0.2, 0.3, 0.4
  scene.obstacles.push_back(box);
  Obstacle mesh = box;
  mesh.name = "mesh";
  mesh.shape = ObstacleShape::Mesh;
  mesh.position_W = Eigen::Vector3d(-1.0, 0.0, 0.5);
  mesh.mesh = std::make_shared<TriangleMesh>(boxMesh(0.5 * box.size));
  scene.obstacles.push_back(mesh);
  CollisionWorld world(scene);
  for (std::size_t o = 0; o < 2; ++o) {
    const Eigen::Vector3d c = scene.obstacles[o].position_W;
    auto sphere = [&](const Eigen::Vector3d& p, double r) { return Capsule{c + p, c + p, r}; };
    // 10 cm clear of the +x face.
    EXPECT_NEAR(world.signedDistance(sphere({0.35, 0, 0}, 0.05), o), 0.10, 1e-6) << o;
    // 3 cm into the +x face.
    EXPECT_NEAR(world.signedDistance(sphere({0.22, 0, 0}, 0.05), o), -0.03, 1e-6) << o;
    // A capsule whose axis crosses the +z face.
    const Capsule crossing{c + Eigen::Vector3d(0, 0, 0.3), c + Eigen::Vector3d(0, 0, 0.6), 0.05};
    EXPECT_LT(world.signedDistance(crossing, o), 0.0) << o;
  }
  // Solid box: a sphere at the centre is as deep as the nearest face plus its radius.
  EXPECT_NEAR(world.signedDistance(Capsule{box.position_W, box.position_W, 0.05}, 0), -0.25, 1e-12);
  // Axis crossing the top face 0.1 deep: deepest axis point 0.1 inside, plus the radius.
  const Capsule down{box.position_W + Eigen::Vector3d(0, 0, 0.3), box.position_W + Eigen::Vector3d(0, 0, 0.6),
                     0.05};
  EXPECT_NEAR(world.signedDistance(down, 0), -0.15, 1e-12);
  // Surface mesh: crossing the surface is reported as depth = radius (see docs/scene-format.md).
  const Capsule down_mesh{mesh.position_W + Eigen::Vector3d(0, 0, 0.3),
                          mesh.position_W + Eigen::Vector3d(0, 0, 0.6), 0.05};
  EXPECT_NEAR(world.signedDistance(down_mesh, 1), -0.05, 1e-6);
}

Scene randomBoxScene(std::mt19937& rng, int count) {
  std::uniform_real_distribution<double> x(-0.8, 0.8), z(0.0, 1.8), s(0.1, 0.6);
  Scene scene;
  for (int i = 0; i < count; ++i) {
    Obstacle o;
    o.name = "box" + std::to_string(i);
    o.position_W = Eigen::Vector3d(x(rng), x(rng), z(rng));
    o.orientation_W = Eigen::Quaterniond(randomRotation(rng));
    o.size = Eigen::Vector3d(s(rng), s(rng), s(rng));
    scene.obstacles.push_back(o);
  }
  return scene;
}

std::array<Eigen::Vector3d, kJointCount> jitteredJoints(std::mt19937& rng, const Skeleton& skeleton) {
  std::uniform_real_distribution<double> j(-0.25, 0.25);
  auto p = skeleton.rest_W;
  for (std::size_t i = 1; i < kJointCount; ++i) p[i] += Eigen::Vector3d(j(rng), j(rng), j(rng));
  return p;
}

TEST(CollisionWorld, QueryAgreesWithPairByPairDistancesOverRandomScenes) {
  std::mt19937 rng(5);
  const Skeleton skeleton = defaultSkeleton(1.75);
  const BodySizes sizes = bodySizesFor(skeleton);
  int contacts = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Scene scene = randomBoxScene(rng, 10);
    CollisionWorld world(scene);
    const BodyGeometry body = bodyGeometryOf(jitteredJoints(rng, skeleton), sizes);
    CollisionReport report;
    world.query(body, report);
    ASSERT_TRUE(report.evaluated);
    ASSERT_EQ(report.obstacle_count, 10);
    int expected_contacts = 0;
    double min_all = std::numeric_limits<double>::infinity();
    for (std::size_t o = 0; o < scene.obstacles.size(); ++o) {
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t p = 0; p < kBodyPartCount; ++p) {
        const double d = world.signedDistance(body.parts[p], o);
        best = std::min(best, d);
        if (d < 0.0) {
          ++expected_contacts;
          bool listed = false;
          for (int k = 0; k < report.contact_count; ++k)
            listed |= report.contacts[k].obstacle == int(o) && index(report.contacts[k].part) == p &&
                      std::abs(report.contacts[k].depth + d) < 1e-12;
          EXPECT_TRUE(listed || report.contacts_dropped > 0) << "part " << p << " obstacle " << o;
        }
      }
      EXPECT_DOUBLE_EQ(report.nearest[o].distance, best) << "obstacle " << o;
      EXPECT_DOUBLE_EQ(world.signedDistance(body.part(report.nearest[o].nearest_part), o), best);
      EXPECT_EQ(report.obstacleColliding(o), best < 0.0);
      min_all = std::min(min_all, best);
    }
    EXPECT_EQ(report.contact_count + report.contacts_dropped, expected_contacts);
    EXPECT_EQ(report.colliding(), expected_contacts > 0);
    EXPECT_DOUBLE_EQ(report.min_distance, min_all);
    contacts += expected_contacts;
  }
  EXPECT_GT(contacts, 100);
}

TEST(CollisionWorld, QueryDoesNotAllocateAfterConstruction) {
  std::mt19937 rng(9);
  const Skeleton skeleton = defaultSkeleton(1.75);
  const BodySizes sizes = bodySizesFor(skeleton);
  Scene scene = randomBoxScene(rng, 10);
  Obstacle mesh;
  mesh.name = "mesh";
  mesh.shape = ObstacleShape::Mesh;
  mesh.position_W = Eigen::Vector3d(0.3, 0.0, 1.2);
  mesh.mesh = std::make_shared<TriangleMesh>(boxMesh(Eigen::Vector3d(0.2, 0.2, 0.2)));
  scene.obstacles.push_back(mesh);
  CollisionWorld world(scene);
  std::vector<BodyGeometry> bodies;
  for (int i = 0; i < 50; ++i) bodies.push_back(bodyGeometryOf(jitteredJoints(rng, skeleton), sizes));
  CollisionReport report;
  world.query(bodies[0], report);  // warm-up
  test::AllocationScope scope;
  for (const auto& body : bodies) world.query(body, report);
  EXPECT_EQ(scope.count(), 0u);
}

TEST(CollisionWorld, RejectsBadObstaclesNamingThem) {
  Scene scene;
  Obstacle o;
  o.name = "crate";
  o.size = Eigen::Vector3d(0.2, -0.1, 0.3);
  scene.obstacles.push_back(o);
  try {
    CollisionWorld world(scene);
    FAIL() << "negative size accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("crate"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("size"), std::string::npos) << e.what();
  }
  scene.obstacles[0].size = Eigen::Vector3d::Constant(0.2);
  scene.obstacles[0].shape = ObstacleShape::Mesh;
  EXPECT_THROW(CollisionWorld{scene}, std::invalid_argument);  // mesh without triangles
}

TEST(CollisionWorld, NonFinitePostureGivesNoContactsAndNoCrash) {
  Scene scene;
  scene.obstacles.push_back(Obstacle{});
  CollisionWorld world(scene);
  auto joints = defaultSkeleton().rest_W;
  joints[index(Joint::ElbowLeft)] = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  CollisionReport report;
  world.query(bodyGeometryOf(joints, bodySizesFor(1.75)), report);
  EXPECT_TRUE(report.evaluated);
  EXPECT_FALSE(std::isnan(report.min_distance));
}

}  // namespace
}  // namespace reachlab::ik
