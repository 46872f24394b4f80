// Binary snapshot of the complete World state (checkpoints). Everything that influences later
// steps is written: bodies, persistent contacts with impulses, state and necks, the generator
// state, the clock and the statistics. Reading it back into a World made with the same settings
// continues bit-identically.
#include <cstring>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <type_traits>

#include "world.hpp"

namespace compacta {

namespace {

constexpr std::uint64_t kMagic = 0x32415453504d4f43ull;  // "COMPSTA" + version byte 2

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

template <class T>
void get(std::istream& in, T& value) {
  in.read(reinterpret_cast<char*>(&value), sizeof(T));
  if (!in) throw std::runtime_error("state snapshot truncated");
}

template <class T>
void get_vector(std::istream& in, std::vector<T>& v) {
  std::uint64_t n = 0;
  get(in, n);
  if (n > (1ull << 34)) throw std::runtime_error("state snapshot corrupt");
  v.resize(n);
  in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
  if (!in) throw std::runtime_error("state snapshot truncated");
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
  if (magic != kMagic) throw std::runtime_error("not a compacta state snapshot");
  get_vector(in, bodies_.velocity);
  get_vector(in, bodies_.mass);
  get_vector(in, bodies_.pose);
  get_vector(in, bodies_.info);
  get_vector(in, bodies_.disks);
  contacts_.read_state(in);
  std::uint64_t rng_state = 0;
  get(in, rng_state);
  rng_.set_state(rng_state);
  get(in, time_);
  get(in, last_);
  get(in, run_);
}

void ContactSet::write_state(std::ostream& out) const {
  put_vector(out, rows_);
  put_vector(out, info_);
}

void ContactSet::read_state(std::istream& in) {
  get_vector(in, rows_);
  get_vector(in, info_);
}

}  // namespace compacta
