// libFuzzer target: any bytes, split at 0x00 as a receiver does, decoded;
// whatever decodes must re-encode to the same frame and decode again.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "protocol/protocol.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  size_t start = 0;
  for (size_t i = 0; i <= size; ++i) {
    if (i < size && data[i] != 0) continue;
    mearm_packet p;
    if (mearm_frame_decode(data + start, i - start, &p) == MEARM_DECODE_OK) {
      uint8_t frame[MEARM_MAX_FRAME];
      const size_t n = mearm_frame_encode(p.type, p.seq, p.payload, p.length, frame, sizeof frame);
      if (n == 0 || frame[n - 1] != 0) std::abort();
      mearm_packet again;
      if (mearm_frame_decode(frame, n - 1, &again) != MEARM_DECODE_OK || again.length != p.length ||
          std::memcmp(again.payload, p.payload, p.length) != 0) {
        std::abort();
      }
      mearm_hello h;
      mearm_set_joints s;
      mearm_ack a;
      mearm_state st;
      (void)mearm_hello_unpack(&p, &h);
      (void)mearm_set_joints_unpack(&p, &s);
      (void)mearm_ack_unpack(&p, &a);
      (void)mearm_state_unpack(&p, &st);
    }
    start = i + 1;
  }
  return 0;
}
