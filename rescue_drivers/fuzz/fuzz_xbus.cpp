// libFuzzer harness of the Xbus host side: arbitrary bytes through the frame parser in arbitrary pieces and every
// payload decoder (MTData2, legacy MTData in each layout).
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "rescue_drivers/xbus.h"

using namespace rescue_drivers::xbus;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  StreamParser p;
  const size_t piece = size ? 1 + data[0] % 53 : 1;
  for (size_t a = 0; a < size; a += piece) {
    p.feed(data + a, std::min(piece, size - a));
    Message m;
    while (p.next(&m)) {
      Sample s;
      std::string err;
      decodeMtData2(m.payload, &s, &err);
      for (uint16_t mode : {0x0002, 0x0004, 0x0006})
        for (uint32_t settings : {0x0u, 0x1u, 0x5u, 0x9u}) decodeMtData(m.payload, mode, settings, &s, &err);
      const auto again = encode(m);
      if (again.size() < m.payload.size() + 5) std::abort();
    }
  }
  return 0;
}
