// libFuzzer harness of the MCU protocol, both sides: arbitrary bytes in arbitrary pieces through the frame parser;
// every frame through the host's decoders (IDENT, SENSORS) and the MCU's command handler with its watchdog. A frame
// that parses must encode back to the same bytes' length, and decoded sensor frames must encode back identically.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "rescue_drivers/mcu.h"

using namespace rescue_drivers::mcu;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  StreamParser p;
  Device d(Ident{});
  const size_t piece = size ? 1 + data[0] % 61 : 1;
  double t = 0;
  for (size_t a = 0; a < size; a += piece) {
    p.feed(data + a, std::min(piece, size - a));
    Frame f;
    while (p.next(&f)) {
      if (encode(f).size() != f.payload.size() + 6) std::abort();
      std::string err;
      Ident id;
      decodeIdent(f, &id, &err);
      SensorFrame s;
      if (decodeSensors(f, &s, &err) && encodeSensors(s).payload != f.payload) std::abort();
      t += 0.01 * (f.type % 50);
      d.handle(f, t);
      d.update(t);
      if (d.tripped() && (d.leftSpeed() != 0.0 || d.rightSpeed() != 0.0)) std::abort();  // a tripped MCU drives
    }
  }
  return 0;
}
