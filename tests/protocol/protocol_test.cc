// The shared serial protocol: CRC and COBS against their published vectors,
// round trips of every message, and every single-byte corruption and every
// truncation of valid frames rejected.
#include "protocol/protocol.h"

#include <cstring>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace mearm::protocol {
namespace {

using Bytes = std::vector<uint8_t>;

Bytes Cobs(const Bytes& in) {
  Bytes out(in.size() + in.size() / 254 + 1);
  const size_t n = mearm_cobs_encode(in.data(), in.size(), out.data(), out.size());
  EXPECT_GT(n, 0u);
  out.resize(n);
  return out;
}

Bytes Frame(uint8_t type, uint8_t seq, const Bytes& payload) {
  Bytes out(MEARM_MAX_FRAME);
  const size_t n = mearm_frame_encode(type, seq, payload.data(), static_cast<uint8_t>(payload.size()), out.data(), out.size());
  EXPECT_GT(n, 0u);
  out.resize(n);
  return out;
}

// What a receiver does: split at 0x00 and decode every part. True when any
// part decodes.
bool AnyPartDecodes(const Bytes& bytes) {
  size_t start = 0;
  for (size_t i = 0; i <= bytes.size(); ++i) {
    if (i == bytes.size() || bytes[i] == 0) {
      mearm_packet p;
      if (i > start && mearm_frame_decode(bytes.data() + start, i - start, &p) == MEARM_DECODE_OK) return true;
      start = i + 1;
    }
  }
  return false;
}

TEST(Crc16, IsMcrf4xx) {
  const char* check = "123456789";
  EXPECT_EQ(mearm_crc16(reinterpret_cast<const uint8_t*>(check), 9), 0x6F91);  // the catalogue's check value
  EXPECT_EQ(mearm_crc16(nullptr, 0), 0xFFFF);
}

TEST(Cobs, PublishedVectors) {
  EXPECT_EQ(Cobs({0x00}), (Bytes{0x01, 0x01}));
  EXPECT_EQ(Cobs({0x00, 0x00}), (Bytes{0x01, 0x01, 0x01}));
  EXPECT_EQ(Cobs({0x11, 0x22, 0x00, 0x33}), (Bytes{0x03, 0x11, 0x22, 0x02, 0x33}));
  EXPECT_EQ(Cobs({0x11, 0x22, 0x33, 0x44}), (Bytes{0x05, 0x11, 0x22, 0x33, 0x44}));
  EXPECT_EQ(Cobs({0x11, 0x00, 0x00, 0x00}), (Bytes{0x02, 0x11, 0x01, 0x01, 0x01}));
  Bytes run(254), expected(255);
  for (int i = 0; i < 254; ++i) run[i] = expected[i + 1] = static_cast<uint8_t>(i + 1);
  expected[0] = 0xFF;
  EXPECT_EQ(Cobs(run), expected);  // 01..FE → FF 01..FE
  Bytes run0 = run;
  run0.insert(run0.begin(), 0x00);
  Bytes expected0 = expected;
  expected0.insert(expected0.begin(), 0x01);
  EXPECT_EQ(Cobs(run0), expected0);  // 00 01..FE → 01 FF 01..FE
}

TEST(Cobs, RoundTripsRandomDataAndRejectsMalformed) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 2000; ++trial) {
    Bytes in(rng() % 600);
    for (auto& b : in) b = static_cast<uint8_t>(rng() % 4 == 0 ? 0 : rng());
    const Bytes enc = Cobs(in);
    for (uint8_t b : enc) ASSERT_NE(b, 0);
    Bytes out(in.size() + 1);
    const long n = mearm_cobs_decode(enc.data(), enc.size(), out.data(), out.size());
    ASSERT_EQ(n, static_cast<long>(in.size()));
    out.resize(static_cast<size_t>(n));
    ASSERT_EQ(out, in);
  }
  uint8_t out[8];
  const uint8_t past_end[] = {0x05, 0x11, 0x22};
  EXPECT_EQ(mearm_cobs_decode(past_end, 3, out, sizeof out), -1);
  const uint8_t zero_inside[] = {0x03, 0x11, 0x00};
  EXPECT_EQ(mearm_cobs_decode(zero_inside, 3, out, sizeof out), -1);
  const uint8_t too_big[] = {0x09, 1, 2, 3, 4, 5, 6, 7, 8};
  EXPECT_EQ(mearm_cobs_decode(too_big, 9, out, 4), -1);  // never writes past the buffer
}

TEST(Frame, EveryMessageRoundTrips) {
  mearm_hello h{};
  h.protocol_version = MEARM_PROTOCOL_VERSION;
  h.firmware_version = 0x0102;
  h.joint_count = MEARM_JOINTS;
  for (int i = 0; i < MEARM_JOINTS; ++i) h.pulse_min_us[i] = static_cast<uint16_t>(500 + i), h.pulse_max_us[i] = static_cast<uint16_t>(2500 - i);
  h.reset_cause = 8;
  uint8_t payload[MEARM_MAX_PAYLOAD];
  Bytes f = Frame(MEARM_MSG_HELLO, 7, Bytes(payload, payload + mearm_hello_pack(&h, payload)));
  ASSERT_EQ(f.back(), 0);
  mearm_packet p;
  ASSERT_EQ(mearm_frame_decode(f.data(), f.size() - 1, &p), MEARM_DECODE_OK);
  EXPECT_EQ(p.type, MEARM_MSG_HELLO);
  EXPECT_EQ(p.seq, 7);
  mearm_hello h2{};
  ASSERT_TRUE(mearm_hello_unpack(&p, &h2));
  EXPECT_EQ(h2.firmware_version, 0x0102);
  EXPECT_EQ(h2.pulse_max_us[4], 2496);
  EXPECT_EQ(h2.reset_cause, 8);

  mearm_set_joints s{{1500, 0, 65535, 1234, 2000}};
  f = Frame(MEARM_MSG_SET_JOINTS, 255, Bytes(payload, payload + mearm_set_joints_pack(&s, payload)));
  ASSERT_EQ(mearm_frame_decode(f.data(), f.size() - 1, &p), MEARM_DECODE_OK);
  mearm_set_joints s2{};
  ASSERT_TRUE(mearm_set_joints_unpack(&p, &s2));
  EXPECT_EQ(std::memcmp(s.pulse_us, s2.pulse_us, sizeof s.pulse_us), 0);
  EXPECT_FALSE(mearm_hello_unpack(&p, &h2));  // the wrong type is refused

  mearm_ack a{9, MEARM_STATUS_CLAMPED, 0x05};
  f = Frame(MEARM_MSG_NACK, 10, Bytes(payload, payload + mearm_ack_pack(&a, payload)));
  ASSERT_EQ(mearm_frame_decode(f.data(), f.size() - 1, &p), MEARM_DECODE_OK);
  mearm_ack a2{};
  ASSERT_TRUE(mearm_ack_unpack(&p, &a2));
  EXPECT_EQ(a2.seq, 9);
  EXPECT_EQ(a2.clamped_mask, 0x05);

  mearm_state st{{1000, 1100, 1200, 1300, 1400}, MEARM_FLAG_ARMED | MEARM_FLAG_HOLDING, 3, 0, 65535};
  f = Frame(MEARM_MSG_STATE, 0, Bytes(payload, payload + mearm_state_pack(&st, payload)));
  ASSERT_EQ(mearm_frame_decode(f.data(), f.size() - 1, &p), MEARM_DECODE_OK);
  mearm_state st2{};
  ASSERT_TRUE(mearm_state_unpack(&p, &st2));
  EXPECT_EQ(st2.applied_us[4], 1400);
  EXPECT_EQ(st2.flags, MEARM_FLAG_ARMED | MEARM_FLAG_HOLDING);
  EXPECT_EQ(st2.framing_errors, 65535);

  for (uint8_t type : {MEARM_MSG_ARM, MEARM_MSG_DISARM, MEARM_MSG_ESTOP}) {
    f = Frame(type, 1, {});
    ASSERT_EQ(mearm_frame_decode(f.data(), f.size() - 1, &p), MEARM_DECODE_OK);
    EXPECT_EQ(p.type, type);
    EXPECT_EQ(p.length, 0);
  }
  uint8_t big[MEARM_MAX_PAYLOAD + 1] = {};
  uint8_t out[MEARM_MAX_FRAME + 8];
  EXPECT_EQ(mearm_frame_encode(MEARM_MSG_STATE, 0, big, MEARM_MAX_PAYLOAD + 1, out, sizeof out), 0u);
  EXPECT_EQ(mearm_frame_encode(MEARM_MSG_STATE, 0, big, 4, out, 5), 0u);  // too small an output
}

std::vector<Bytes> SampleFrames() {
  std::vector<Bytes> frames;
  std::mt19937 rng(11);
  for (int k = 0; k < 12; ++k) {
    Bytes payload(k == 0 ? 0 : 1 + rng() % MEARM_MAX_PAYLOAD);
    for (auto& b : payload) b = static_cast<uint8_t>(k % 3 == 0 ? 0 : rng());  // some all-zero payloads
    frames.push_back(Frame(static_cast<uint8_t>(1 + k % 8), static_cast<uint8_t>(rng()), payload));
  }
  return frames;
}

TEST(Frame, EverySingleByteCorruptionIsRejected) {
  int variants = 0;
  for (const Bytes& frame : SampleFrames()) {
    const Bytes body(frame.begin(), frame.end() - 1);  // without the delimiter
    for (size_t i = 0; i < body.size(); ++i) {
      for (int v = 0; v < 256; ++v) {
        if (v == body[i]) continue;
        Bytes bad = body;
        bad[i] = static_cast<uint8_t>(v);
        ASSERT_FALSE(AnyPartDecodes(bad)) << "byte " << i << " = " << v;
        ++variants;
      }
    }
  }
  EXPECT_GT(variants, 12 * 6 * 255);
}

TEST(Frame, EveryTruncationIsRejectedWithItsReason) {
  for (const Bytes& frame : SampleFrames()) {
    mearm_packet p;
    for (size_t n = 0; n + 1 < frame.size(); ++n) {
      const mearm_decode_status s = mearm_frame_decode(frame.data(), n, &p);
      ASSERT_NE(s, MEARM_DECODE_OK) << n << " of " << frame.size() - 1;
      if (n == 0) {
        EXPECT_EQ(s, MEARM_DECODE_EMPTY);
      }
    }
    EXPECT_EQ(mearm_frame_decode(frame.data(), frame.size() - 1, &p), MEARM_DECODE_OK);
  }
}

TEST(Frame, AnotherProtocolVersionIsNamed) {
  uint8_t packet[MEARM_HEADER_BYTES + MEARM_CRC_BYTES] = {2, MEARM_MSG_ARM, 0, 0, 0, 0};
  const uint16_t crc = mearm_crc16(packet, MEARM_HEADER_BYTES);
  packet[4] = static_cast<uint8_t>(crc & 0xFF);
  packet[5] = static_cast<uint8_t>(crc >> 8);
  uint8_t frame[16];
  const size_t n = mearm_cobs_encode(packet, sizeof packet, frame, sizeof frame);
  mearm_packet p;
  EXPECT_EQ(mearm_frame_decode(frame, n, &p), MEARM_DECODE_BAD_VERSION);
  Bytes long_frame(MEARM_MAX_FRAME + 1, 0x01);
  EXPECT_EQ(mearm_frame_decode(long_frame.data(), long_frame.size(), &p), MEARM_DECODE_TOO_LONG);
}

}  // namespace
}  // namespace mearm::protocol
