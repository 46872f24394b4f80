#include "bodies.hpp"

namespace compacta {

std::uint32_t Bodies::add(const BodyVelocity& v, const BodyMass& m, const BodyPose& p,
                          const BodyInfo& i) {
  const auto index = size();
  velocity.push_back(v);
  mass.push_back(m);
  pose.push_back(p);
  info.push_back(i);
  if (i.kind == BodyKind::disk) disks.push_back(index);
  return index;
}

}  // namespace compacta
