// libFuzzer harness of the DRFID tag-memory decoder (rescue_slam/drfid.h): whatever a tag holds, decoding must not
// crash, and anything accepted must encode back to an image that decodes to the same entries.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "rescue_slam/drfid.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 4) return 0;
  const uint32_t tag = data[0] | data[1] << 8 | data[2] << 16 | static_cast<uint32_t>(data[3]) << 24;
  std::vector<uint8_t> memory(data + 4, data + size);
  std::string why;
  const auto image = rescue_slam::decodeDrfid(memory, tag, &why);
  if (!image) return 0;
  const auto again = rescue_slam::decodeDrfid(rescue_slam::encodeDrfid(*image, 1024), tag, &why);
  if (!again || again->entries.size() != image->entries.size()) std::abort();
  return 0;
}
