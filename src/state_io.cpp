// Binary snapshot of the complete World state (checkpoints). Everything that influences later
// steps is written: bodies, persistent contacts with impulses, state and necks, the generator
// state, the clock and the statistics. Reading it back into a World made with the same settings
// continues bit-identically.
//
// Reading trusts nothing: every count is checked against the bytes that are left, every index
// against the body count, every enum and bool byte against its values, every number of the
// geometry for finiteness, before any of it is used. A snapshot that fails is refused with
// std::runtime_error and the World is left as it was.
#include <cmath>
#include <cstddef>
#include <cstring>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "world.hpp"

namespace compacta {

namespace {

constexpr std::uint64_t kMagic = 0x34415453504d4f43ull;  // "COMPSTA" + version byte 4

[[noreturn]] void corrupt(const std::string& what) {
  throw std::runtime_error("state snapshot corrupt: " + what);
}

template <class T>
void put(std::ostream& out, const T& value) {
  static_assert(std::is_trivially_copyable_v<T>);
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}

template <class T>
void put_vector(std::ostream& out, const std::vector<T>& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  put(out, static_cast<std::uint64_t>(v.size()));
  out.write(reinterpret_cast<const char*>(v.data()),
            static_cast<std::streamsize>(v.size() * sizeof(T)));
}

// Bytes left in the stream (its end found by seeking); a stream that cannot seek reports 2⁶².
std::uint64_t bytes_left(std::istream& in) {
  const auto here = in.tellg();
  if (here < 0) return 1ull << 62;
  in.seekg(0, std::ios::end);
  const auto end = in.tellg();
  in.seekg(here);
  return end >= here ? static_cast<std::uint64_t>(end - here) : 0;
}

template <class T>
void get(std::istream& in, T& value) {
  static_assert(std::is_trivially_copyable_v<T>);
  in.read(reinterpret_cast<char*>(&value), sizeof(T));
  if (!in) throw std::runtime_error("state snapshot truncated");
}

template <class T>
void get_vector(std::istream& in, std::vector<T>& v, const char* what) {
  static_assert(std::is_trivially_copyable_v<T>);
  std::uint64_t n = 0;
  get(in, n);
  if (n > bytes_left(in) / sizeof(T)) {
    corrupt(std::string(what) + ": " + std::to_string(n) + " entries, more than the bytes left");
  }
  v.resize(n);
  in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
  if (!in) throw std::runtime_error("state snapshot truncated");
}

// The byte of a one-byte member (a bool or an enum) read as a byte, so that a value outside the
// type's range is seen before the member is ever loaded as its type.
template <class T>
std::uint8_t byte_at(const T& object, std::size_t offset) {
  std::uint8_t b = 0;
  std::memcpy(&b, reinterpret_cast<const unsigned char*>(&object) + offset, 1);
  return b;
}

bool finite(Vec2 v) {
  return std::isfinite(v.x) && std::isfinite(v.y);
}

bool valid_material(const Material& m) {
  return std::isfinite(m.friction) && m.friction >= 0 && std::isfinite(m.rolling_friction) &&
         m.rolling_friction >= 0 && std::isfinite(m.torsion_friction) && m.torsion_friction >= 0 &&
         std::isfinite(m.cohesion_force) && m.cohesion_force >= 0 &&
         std::isfinite(m.cohesion_range) && m.cohesion_range > 0 &&
         byte_at(m, offsetof(Material, rolling_law)) <= static_cast<std::uint8_t>(RollingLaw::neck);
}

void validate_bodies(const Bodies& b, const WorldSettings& s) {
  const std::size_t n = b.info.size();
  if (b.velocity.size() != n || b.mass.size() != n || b.pose.size() != n) {
    corrupt("the body arrays differ in length");
  }
  if (n >= (1ull << 32)) corrupt("too many bodies");
  std::size_t disks = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const BodyInfo& info = b.info[k];
    const std::uint8_t kind = byte_at(info, offsetof(BodyInfo, kind));
    const std::uint8_t gravity = byte_at(info, offsetof(BodyInfo, feels_gravity));
    const std::uint8_t drive = byte_at(info, offsetof(BodyInfo, drive));
    if (kind > static_cast<std::uint8_t>(BodyKind::piston) || gravity > 1 ||
        drive > static_cast<std::uint8_t>(PistonDrive::velocity)) {
      corrupt("body " + std::to_string(k) + ": kind, drive or gravity flag out of range");
    }
    const BodyMass& m = b.mass[k];
    const bool numbers =
        finite(b.pose[k].x) && std::isfinite(b.pose[k].angle) && finite(b.velocity[k].v) &&
        std::isfinite(b.velocity[k].w) && finite(m.inv_mass) && m.inv_mass.x >= 0 &&
        m.inv_mass.y >= 0 && std::isfinite(m.inv_inertia) && m.inv_inertia >= 0 &&
        std::isfinite(m.radius) && std::isfinite(info.mass) && std::isfinite(info.inertia) &&
        finite(info.normal) && finite(info.force) && std::isfinite(info.torque);
    if (!numbers) corrupt("body " + std::to_string(k) + ": a number is not finite or negative");
    if (info.kind == BodyKind::disk) {
      ++disks;
      if (!(m.radius > 0) || !(info.mass > 0)) {
        corrupt("disk " + std::to_string(k) + ": radius and mass must be positive");
      }
      if (s.periodic_x && !(b.pose[k].x.x >= 0 && b.pose[k].x.x < s.period_x)) {
        corrupt("disk " + std::to_string(k) + ": outside the periodic box");
      }
    } else {
      if (!valid_material(info.material)) corrupt("wall " + std::to_string(k) + ": material");
      if (std::abs(length(info.normal) - 1.0) > 1e-9) {
        corrupt("wall " + std::to_string(k) + ": its normal is not a unit vector");
      }
    }
  }
  if (b.disks.size() != disks) corrupt("the disk list does not match the body kinds");
  for (std::size_t k = 0; k < b.disks.size(); ++k) {
    const std::uint32_t d = b.disks[k];
    if (d >= n || b.info[d].kind != BodyKind::disk || (k > 0 && d <= b.disks[k - 1])) {
      corrupt("disk list entry " + std::to_string(k) + " is not an ascending disk index");
    }
  }
}

}  // namespace

void World::write_state(std::ostream& out) const {
  put(out, kMagic);
  put_vector(out, bodies_.velocity);
  put_vector(out, bodies_.mass);
  put_vector(out, bodies_.pose);
  put_vector(out, bodies_.info);
  put_vector(out, bodies_.disks);
  contacts_.write_state(out);
  put(out, rng_.state());
  put(out, time_);
  put(out, last_);
  put(out, run_);
}

void World::read_state(std::istream& in) {
  std::uint64_t magic = 0;
  get(in, magic);
  if (magic != kMagic) throw std::runtime_error("not a compacta state snapshot of this version");
  Bodies bodies;
  get_vector(in, bodies.velocity, "velocities");
  get_vector(in, bodies.mass, "masses");
  get_vector(in, bodies.pose, "poses");
  get_vector(in, bodies.info, "body info");
  get_vector(in, bodies.disks, "disk list");
  validate_bodies(bodies, settings_);
  ContactSet contacts;
  contacts.read_state(in, bodies);
  std::uint64_t rng_state = 0;
  get(in, rng_state);
  double time = 0.0;
  get(in, time);
  if (!std::isfinite(time)) corrupt("the clock is not finite");
  StepStats last;
  get(in, last);
  if (byte_at(last, offsetof(StepStats, converged)) > 1) corrupt("step statistics");
  RunStats run;
  get(in, run);
  if (in.peek() != std::char_traits<char>::eof()) corrupt("bytes after the end of the state");
  bodies_ = std::move(bodies);
  contacts_ = std::move(contacts);
  rng_.set_state(rng_state);
  time_ = time;
  last_ = last;
  run_ = run;
}

void ContactSet::write_state(std::ostream& out) const {
  put_vector(out, rows_);
  put_vector(out, info_);
}

void ContactSet::read_state(std::istream& in, const Bodies& bodies) {
  std::vector<ContactRow> rows;
  std::vector<ContactInfo> info;
  get_vector(in, rows, "contact rows");
  get_vector(in, info, "contact info");
  if (rows.size() != info.size()) corrupt("contact rows and their info differ in number");
  const std::uint32_t n = bodies.size();
  constexpr std::uint8_t kStates = kClosed | kSliding | kRolling;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const ContactRow& r = rows[k];
    const std::string which = "contact " + std::to_string(k);
    if (r.i >= n || r.j >= n || r.i == r.j || !bodies.is_disk(r.j)) {
      corrupt(which + ": body indices out of range");
    }
    if (k > 0 && !(rows[k - 1].i < r.i || (rows[k - 1].i == r.i && rows[k - 1].j < r.j))) {
      corrupt(which + ": the rows are not sorted by (i, j)");
    }
    if ((r.state & ~kStates) != 0) corrupt(which + ": state bits out of range");
    if (byte_at(info[k], offsetof(ContactInfo, neck)) > 1) corrupt(which + ": neck flag");
    const double numbers[] = {r.n.x,      r.n.y,      r.ri,   r.rj,        r.w_nn,
                              r.w_tt,     r.w_rr,     r.w_tr, r.un_target, r.cohesion_impulse,
                              r.mu,       r.roll_arm, r.pn,   r.pt,        r.pr,
                              info[k].gap};
    for (const double v : numbers) {
      if (!std::isfinite(v)) corrupt(which + ": a number is not finite");
    }
  }
  rows_ = std::move(rows);
  info_ = std::move(info);
}

}  // namespace compacta
