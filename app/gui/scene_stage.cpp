#include "gui/scene_stage.h"

namespace reachlab::app {

SceneStage::SceneStage(const ik::Scene& scene, const ik::Skeleton& skeleton)
    : m_scene(scene),
      m_sizes(ik::bodySizesFor(skeleton)),
      m_world(std::make_unique<ik::CollisionWorld>(scene)),
      m_analytic_cloud(m_reach, 1 << 16),
      m_numeric_cloud(m_reach, 1 << 16) {}

void SceneStage::process(pipeline::FrameResult& r) {
  const ik::Posture* postures[2] = {&r.analytic, &r.numeric};
  ik::CollisionReport* reports[2] = {&r.collision_analytic, &r.collision_numeric};
  std::array<ik::ReachSample, 2>* samples[2] = {&r.reach.analytic, &r.reach.numeric};
  ik::ReachCloud* clouds[2] = {&m_analytic_cloud, &m_numeric_cloud};
  for (int s = 0; s < 2; ++s) {
    *reports[s] = ik::CollisionReport{};
    if (!postures[s]->valid) continue;
    m_world->query(ik::bodyGeometryOf(*postures[s], m_sizes), *reports[s]);
    for (ik::Side hand : {ik::Side::Left, ik::Side::Right}) {
      ik::ReachSample sample = ik::tagWrist(*postures[s], r.goals, hand, *reports[s], m_reach, r.index);
      (*samples[s])[static_cast<std::size_t>(hand)] = sample;
      clouds[s]->add(sample);
    }
  }
  r.collision_truth = ik::CollisionReport{};
  if (r.truth) m_world->query(ik::bodyGeometryOf(r.truth->p_W, m_sizes), r.collision_truth);
}

void SceneStage::setScene(const ik::Scene& scene) {
  auto world = std::make_unique<ik::CollisionWorld>(scene);  // throws before anything changes
  m_world = std::move(world);
  m_scene = scene;
}

void SceneStage::clearClouds() {
  m_analytic_cloud.clear();
  m_numeric_cloud.clear();
}

}  // namespace reachlab::app
