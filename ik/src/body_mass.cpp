#include "reachlab/ik/body_mass.h"

namespace reachlab::ik {

Eigen::Vector3d centreOfMass(const std::array<Eigen::Vector3d, kJointCount>& p_W, const MassDistribution& m) {
  const auto along = [&](Joint from, Joint to, double fraction) -> Eigen::Vector3d {
    return p_W[index(from)] + fraction * (p_W[index(to)] - p_W[index(from)]);
  };
  const double total = m.lower_body + m.back + m.thorax;
  return (m.lower_body * along(Joint::Foot, Joint::Back, m.lower_body_fraction) +
          m.back * along(Joint::Back, Joint::Thorax, m.back_fraction) +
          m.thorax * along(Joint::Thorax, Joint::Neck, m.thorax_fraction)) /
         total;
}

}  // namespace reachlab::ik
