// libFuzzer harness of the RFID reader framing (host and reader side): arbitrary bytes through the stream parser in
// arbitrary pieces, every reply decoder, and the emulated reader's command handler.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "rescue_drivers/iso15693.h"

using namespace rescue_drivers::iso15693;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  StreamParser p;
  ReaderDevice d;
  Uid u{};
  d.field[u] = {};
  const size_t piece = size ? 1 + data[0] % 31 : 1;
  for (size_t a = 0; a < size; a += piece) {
    p.feed(data + a, std::min(piece, size - a));
    Frame f;
    while (p.next(&f)) {
      std::vector<Uid> uids;
      std::vector<uint8_t> out;
      std::string err;
      if (parseInventory(f, &uids, &err) && f.code == OK && uids.size() != f.data[0]) std::abort();
      parseReadBlocks(f, 1 + f.code % 32, &out, &err);
      parseWriteBlocks(f, &err);
      const auto reply = d.handle(f);
      if (reply.size() < 5 || reply[0] != kStx) std::abort();
    }
  }
  return 0;
}
