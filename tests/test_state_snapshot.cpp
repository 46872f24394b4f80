// A World state snapshot (World::read_state) is validated before it is used: counts against
// the bytes, indices against the bodies, enum and bool bytes against their values. A corrupt
// snapshot throws and leaves the World as it was (no crash, no invalid load).
#include <gtest/gtest.h>

#include <cstddef>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>

#include "world.hpp"

namespace compacta {
namespace {

World pile() {
  WorldSettings ws;
  ws.time_step = 1e-2;
  ws.gravity = {0.0, -1.0};
  ws.particle_material = {.friction = 0.3, .cohesion_force = 1.0};
  World w(ws);
  for (int k = 0; k < 12; ++k) {
    w.add_disk({.position = {2.05 * (k % 4), 1.0 + 2.05 * (k / 4)}, .radius = 1.0});
  }
  w.add_wall({.point = {0.0, 0.0}, .normal = {0.0, 1.0}});
  for (int k = 0; k < 60; ++k) w.step();
  return w;
}

std::string snapshot(const World& w) {
  std::ostringstream out(std::ios::binary);
  w.write_state(out);
  return out.str();
}

void read(World& w, const std::string& bytes) {
  std::istringstream in(bytes, std::ios::binary);
  w.read_state(in);
}

// Offsets of the parts (state_io.cpp): magic, then five vectors (count + entries).
struct Layout {
  std::size_t velocity, mass, pose, info, disks, rows, contact_info;
};

Layout layout(const World& w, std::size_t rows) {
  const std::size_t n = w.body_count();
  Layout l{};
  l.velocity = 8 + 8;
  l.mass = l.velocity + n * sizeof(BodyVelocity) + 8;
  l.pose = l.mass + n * sizeof(BodyMass) + 8;
  l.info = l.pose + n * sizeof(BodyPose) + 8;
  l.disks = l.info + n * sizeof(BodyInfo) + 8;
  l.rows = l.disks + w.bodies().disks.size() * 4 + 8;
  l.contact_info = l.rows + rows * sizeof(ContactRow) + 8;
  return l;
}

TEST(StateSnapshot, AnIntactSnapshotReadsBack) {
  const World a = pile();
  World b = pile();
  read(b, snapshot(a));
  EXPECT_EQ(snapshot(b), snapshot(a));
}

TEST(StateSnapshot, OutOfRangeContactIndicesAreRefused) {
  const World a = pile();
  ASSERT_FALSE(a.contacts().empty());
  const Layout l = layout(a, a.contacts().size());
  std::string bytes = snapshot(a);
  const std::uint32_t huge = 1'000'000;
  std::memcpy(bytes.data() + l.rows + offsetof(ContactRow, j), &huge, sizeof huge);
  World b = pile();
  const std::string before = snapshot(b);
  EXPECT_THROW(read(b, bytes), std::runtime_error);
  EXPECT_EQ(snapshot(b), before);  // left as it was
}

TEST(StateSnapshot, ABoolByteOtherThanZeroOrOneIsRefusedBeforeItIsLoaded) {
  const World a = pile();
  const Layout l = layout(a, a.contacts().size());
  std::string bytes = snapshot(a);
  bytes[l.contact_info + offsetof(ContactInfo, neck)] = 2;
  World b = pile();
  EXPECT_THROW(read(b, bytes), std::runtime_error);
  bytes = snapshot(a);
  bytes[l.info + offsetof(BodyInfo, kind)] = 9;
  EXPECT_THROW(read(b, bytes), std::runtime_error);
}

TEST(StateSnapshot, ACountLargerThanTheSnapshotIsRefusedWithoutAllocatingIt) {
  const World a = pile();
  const Layout l = layout(a, a.contacts().size());
  std::string bytes = snapshot(a);
  const std::uint64_t huge = 1ull << 40;
  std::memcpy(bytes.data() + l.rows - 8, &huge, sizeof huge);
  World b = pile();
  EXPECT_THROW(read(b, bytes), std::runtime_error);
}

TEST(StateSnapshot, NonFinitePositionsAreRefused) {
  const World a = pile();
  const Layout l = layout(a, a.contacts().size());
  std::string bytes = snapshot(a);
  const double nan = std::nan("");
  std::memcpy(bytes.data() + l.pose + offsetof(BodyPose, x), &nan, sizeof nan);
  World b = pile();
  EXPECT_THROW(read(b, bytes), std::runtime_error);
}

}  // namespace
}  // namespace compacta
