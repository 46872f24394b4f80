#include "checkpoint.hpp"

#include <cmath>
#include <cstring>
#include <sstream>
#include <type_traits>

namespace compacta {

namespace {

constexpr char kMagic[8] = {'C', 'O', 'M', 'P', 'C', 'K', 'P', 'T'};
constexpr std::size_t kHeader = sizeof kMagic + 4 + 8 + 8;  // magic, version, size, checksum

template <class T>
void put(std::string& out, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

// Reads the payload front to back; every read is checked against the bytes left.
class Bytes {
 public:
  explicit Bytes(std::string_view b) : b_(b) {}
  template <class T>
  T get(const char* what) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (b_.size() < sizeof(T))
      throw CheckpointError(std::string("checkpoint truncated at ") + what);
    T v;
    std::memcpy(&v, b_.data(), sizeof v);
    b_.remove_prefix(sizeof v);
    return v;
  }
  std::string_view take(std::uint64_t n, const char* what) {
    if (n > b_.size()) throw CheckpointError(std::string("checkpoint truncated at ") + what);
    const std::string_view s = b_.substr(0, n);
    b_.remove_prefix(n);
    return s;
  }
  std::size_t left() const { return b_.size(); }

 private:
  std::string_view b_;
};

[[noreturn]] void bad(const std::string& what) {
  throw CheckpointError("checkpoint.bin is corrupt: " + what);
}

void validate(const RunState& r) {
  const double numbers[] = {
      r.applied_stress, r.piston_work,         r.gravity_work,       r.initial_kinetic,
      r.initial_nu,     r.initial_z,           r.period_x,           r.wall_seconds,
      r.drive_work,     r.piston_gravity_work, r.piston_impact_loss, r.initial_piston_kinetic};
  for (const double v : numbers) {
    if (!std::isfinite(v)) bad("a number of the run state is not finite");
  }
  if (!(r.period_x > 0)) bad("L_x is not positive");
  if (r.level < 0 || r.level > 1000) bad("quasi-static level out of range");
  if (r.level_start_step > r.step || r.rest.quiet_steps > r.step || r.rest.window_steps > r.step)
    bad("step counters out of order");
  if (r.finished < 0 || r.finished > 2) bad("finished flag out of range");
  if (r.vtk_frames < 0) bad("negative frame count");
}

}  // namespace

std::uint64_t fnv1a(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  return h;
}

std::string encode_checkpoint(const Checkpoint& c) {
  std::string payload;
  put(payload, c.scenario_hash);
  put(payload, c.run);
  put(payload, c.nu_max);
  put(payload, static_cast<std::uint64_t>(c.vtk_times.size()));
  payload.append(reinterpret_cast<const char*>(c.vtk_times.data()),
                 c.vtk_times.size() * sizeof(double));
  put(payload, static_cast<std::uint64_t>(c.world_state.size()));
  payload += c.world_state;
  std::string out(kMagic, sizeof kMagic);
  put(out, kCheckpointVersion);
  put(out, static_cast<std::uint64_t>(payload.size()));
  put(out, fnv1a(payload));
  return out + payload;
}

Checkpoint decode_checkpoint(std::string_view bytes) {
  if (bytes.size() < kHeader || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    throw CheckpointError("checkpoint.bin is not a compacta checkpoint (or is truncated)");
  }
  Bytes head(bytes.substr(sizeof kMagic, kHeader - sizeof kMagic));
  const auto version = head.get<std::uint32_t>("version");
  if (version != kCheckpointVersion) {
    throw CheckpointError("checkpoint.bin has format version " + std::to_string(version) +
                          ", this build reads version " + std::to_string(kCheckpointVersion));
  }
  const auto size = head.get<std::uint64_t>("size");
  const auto checksum = head.get<std::uint64_t>("checksum");
  const std::string_view payload = bytes.substr(kHeader);
  if (size != payload.size()) {
    throw CheckpointError(
        "checkpoint.bin is truncated or extended: " + std::to_string(payload.size()) +
        " payload bytes, the header says " + std::to_string(size));
  }
  if (fnv1a(payload) != checksum) {
    throw CheckpointError("checkpoint.bin is corrupt: its checksum does not match");
  }
  Bytes in(payload);
  Checkpoint c;
  c.scenario_hash = in.get<std::uint64_t>("scenario hash");
  c.run = in.get<RunState>("run state");
  validate(c.run);
  c.nu_max = in.get<double>("nu_max");
  if (!std::isfinite(c.nu_max) || c.nu_max < 0 || c.nu_max > 1) bad("nu_max out of range");
  const auto frames = in.get<std::uint64_t>("frame count");
  if (frames > in.left() / sizeof(double)) bad("frame count larger than the file");
  if (frames != static_cast<std::uint64_t>(c.run.vtk_frames)) {
    bad("frame count differs from the run state's");
  }
  c.vtk_times.resize(frames);
  const std::string_view times = in.take(frames * sizeof(double), "frame times");
  if (!times.empty()) std::memcpy(c.vtk_times.data(), times.data(), times.size());
  for (const double t : c.vtk_times) {
    if (!std::isfinite(t)) bad("a frame time is not finite");
  }
  const auto world_size = in.get<std::uint64_t>("state size");
  c.world_state = std::string(in.take(world_size, "World state"));
  if (in.left() != 0) bad("bytes after the World state");
  return c;
}

void restore_world(const Checkpoint& c, World& world) {
  std::istringstream in(c.world_state, std::ios::binary);
  try {
    world.read_state(in);
  } catch (const std::runtime_error& e) {
    bad(e.what());
  }
  const Bodies& b = world.bodies();
  const RunState& r = c.run;
  if (r.floor >= b.size() || b.info[r.floor].kind != BodyKind::wall) {
    bad("the floor's body index is not a wall");
  }
  if (r.piston >= b.size() || b.info[r.piston].kind != BodyKind::piston) {
    bad("the piston's body index is not the piston");
  }
  if (b.disks.empty()) bad("no disks");
}

}  // namespace compacta
