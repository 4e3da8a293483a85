// libFuzzer harness of the SCIP 2.0 host side: arbitrary bytes, fed in arbitrary pieces, through the stream parser
// and every decoder. Any reply that comes out must be internally consistent (sanitizers catch the rest).
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "rescue_drivers/scip2.h"

using namespace rescue_drivers::scip2;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  StreamParser p(4096);
  size_t a = 0;
  // The first byte chooses the piece size, as a serial port delivers.
  const size_t piece = size ? 1 + data[0] % 97 : 1;
  while (a < size) {
    const size_t n = std::min(piece, size - a);
    p.feed(reinterpret_cast<const char*>(data + a), n);
    a += n;
    Response r;
    while (p.next(&r)) {
      if (r.status.size() != 2) std::abort();
      decodeParameters(r);
      SensorParameters sp;
      sensorParameters(r, &sp);
      ScanData s;
      std::string err;
      if (decodeScan(r, &s, &err) && s.ranges.empty()) std::abort();
    }
  }
  Device d;
  d.handle(std::string(reinterpret_cast<const char*>(data), std::min<size_t>(size, 64)));
  return 0;
}
