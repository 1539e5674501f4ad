// libFuzzer target: the Pixy (CMUcam5) UART block parser, bridge::PixyParser, on arbitrary
// bytes in arbitrary chunks.
//
// Checked: a delivered frame has at most FORAGER_MAX_PIXY_BLOCKS blocks, each with a field
// range the 16-bit protocol allows; the counters never run backwards.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "forager/bridge/pixy.h"

namespace {

void Check(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  forager::bridge::PixyParser parser;
  std::vector<forager_pixy_block> frame;
  uint64_t frames = 0, blocks = 0;
  size_t i = 0;
  while (i < size) {
    const size_t len = data[i] < size - i - 1 ? data[i] : size - i - 1;
    ++i;
    if (parser.Feed(data + i, len, &frame)) {
      Check(frame.size() <= FORAGER_MAX_PIXY_BLOCKS);
      for (const forager_pixy_block& b : frame) {
        Check(b.signature >= 0 && b.signature <= 0xFFFF);
        Check(b.x >= 0 && b.x <= 0xFFFF && b.y >= 0 && b.y <= 0xFFFF);
        Check(b.width >= 0 && b.width <= 0xFFFF && b.height >= 0 && b.height <= 0xFFFF);
      }
    }
    i += len;
    Check(parser.stats().frames >= frames && parser.stats().blocks >= blocks);
    frames = parser.stats().frames;
    blocks = parser.stats().blocks;
  }
  return 0;
}
