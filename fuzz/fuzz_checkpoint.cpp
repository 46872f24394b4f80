// libFuzzer target: the checkpoint reader (decode_checkpoint, then World::read_state through
// restore_world). Every input is read twice: as it is (the header and checksum must refuse
// almost all of them) and with its payload sealed again under a valid checksum, so that
// mutations reach the validation of counts, indices, enums and numbers. Either way the result
// is a CheckpointError or a usable state, never a crash. Seed: a checkpoint.bin of a short run.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "checkpoint.hpp"

namespace {

void read(std::string_view bytes) {
  using namespace compacta;
  try {
    const Checkpoint c = decode_checkpoint(bytes);
    WorldSettings ws;
    ws.periodic_x = true;
    ws.period_x = c.run.period_x;
    World world(ws);
    restore_world(c, world);
  } catch (const CheckpointError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  read(bytes);
  constexpr std::size_t header = 8 + 4 + 8 + 8;  // checkpoint.cpp: magic, version, size, sum
  if (size >= header) {
    std::string sealed(bytes.substr(0, header));
    const std::string_view payload = bytes.substr(header);
    const std::uint32_t version = compacta::kCheckpointVersion;
    const std::uint64_t n = payload.size();
    const std::uint64_t sum = compacta::fnv1a(payload);
    std::memcpy(sealed.data(), "COMPCKPT", 8);
    std::memcpy(sealed.data() + 8, &version, 4);
    std::memcpy(sealed.data() + 12, &n, 8);
    std::memcpy(sealed.data() + 20, &sum, 8);
    read(sealed + std::string(payload));
  }
  return 0;
}
