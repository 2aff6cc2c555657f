// The Uno firmware, the real ELF in simavr, asserted in simulated time:
// handshake, no pulses before ARM, clamping, slew, hold and detach on link
// loss, the watchdog, error counters.
#include <algorithm>
#include <array>
#include <cmath>

#include <gtest/gtest.h>

#include "hil/avr_sim.h"
#include "protocol/protocol.h"

namespace mearm::hil {
namespace {

using Bytes = std::vector<uint8_t>;

// A host's end of the link over AvrSim's UART.
class Link {
 public:
  Link() : sim(MEARM_FIRMWARE_TEST_ELF) {}

  void Send(uint8_t type, const Bytes& payload = {}) {
    uint8_t frame[MEARM_MAX_FRAME];
    const size_t n = mearm_frame_encode(type, seq++, payload.data(), static_cast<uint8_t>(payload.size()), frame, sizeof frame);
    sim.Send(Bytes(frame, frame + n));
  }
  void SetJoints(const std::array<uint16_t, 5>& us) {
    mearm_set_joints s;
    for (int i = 0; i < 5; ++i) s.pulse_us[i] = us[static_cast<std::size_t>(i)];
    uint8_t payload[MEARM_SET_JOINTS_BYTES];
    Send(MEARM_MSG_SET_JOINTS, Bytes(payload, payload + mearm_set_joints_pack(&s, payload)));
  }
  // Boots, sends the targets and ARM, lets the pulses settle, forgets the pulses so far.
  void ArmAt(const std::array<uint16_t, 5>& us) {
    Run(0.02);
    SetJoints(us);
    Send(MEARM_MSG_ARM);
    Run(0.1);
    sim.ClearPulses();
  }
  // Runs, then returns every packet received (frames split at 0x00).
  std::vector<mearm_packet> Run(double seconds) {
    sim.RunFor(seconds);
    for (uint8_t b : sim.TakeOutput()) {
      if (b != 0) {
        pending_.push_back(b);
        continue;
      }
      mearm_packet p;
      if (mearm_frame_decode(pending_.data(), pending_.size(), &p) == MEARM_DECODE_OK) packets_.push_back(p);
      else ++bad_frames;
      pending_.clear();
    }
    std::vector<mearm_packet> out;
    out.swap(packets_);
    return out;
  }
  static const mearm_packet* Find(const std::vector<mearm_packet>& ps, uint8_t type) {
    for (const auto& p : ps) {
      if (p.type == type) return &p;
    }
    return nullptr;
  }
  static const mearm_packet* Last(const std::vector<mearm_packet>& ps, uint8_t type) {
    const mearm_packet* last = nullptr;
    for (const auto& p : ps) {
      if (p.type == type) last = &p;
    }
    return last;
  }

  AvrSim sim;
  uint8_t seq = 0;
  int bad_frames = 0;

 private:
  Bytes pending_;
  std::vector<mearm_packet> packets_;
};

int Edges(const AvrSim& sim) {
  int n = 0;
  for (int j = 0; j < AvrSim::kServoPins; ++j) n += static_cast<int>(sim.pulses(j).size());
  return n;
}

TEST(Firmware, SaysHelloWithItsVersionsAndLimitsAfterReset) {
  Link link;
  const auto ps = link.Run(0.05);
  const mearm_packet* hello = Link::Find(ps, MEARM_MSG_HELLO);
  ASSERT_NE(hello, nullptr) << "no HELLO in 50 ms; bad frames " << link.bad_frames;
  mearm_hello h{};
  ASSERT_TRUE(mearm_hello_unpack(hello, &h));
  EXPECT_EQ(h.protocol_version, MEARM_PROTOCOL_VERSION);
  EXPECT_EQ(h.firmware_version, 0x0100);
  EXPECT_EQ(h.joint_count, 5);
  EXPECT_EQ(h.pulse_min_us[0], 600);
  EXPECT_EQ(h.pulse_max_us[4], 2100);
  EXPECT_EQ(h.reset_cause & 8, 0);  // not the watchdog
  link.Send(MEARM_MSG_HELLO);       // asked again, it answers again
  EXPECT_NE(Link::Find(link.Run(0.02), MEARM_MSG_HELLO), nullptr);
  EXPECT_EQ(link.bad_frames, 0);
}

TEST(Firmware, NoPulsesBeforeArmAndArmNeedsATarget) {
  Link link;
  link.Run(0.05);
  link.Send(MEARM_MSG_ARM);
  auto ps = link.Run(0.05);
  const mearm_packet* nack = Link::Find(ps, MEARM_MSG_NACK);
  ASSERT_NE(nack, nullptr);
  mearm_ack a{};
  ASSERT_TRUE(mearm_ack_unpack(nack, &a));
  EXPECT_EQ(a.status, MEARM_STATUS_NO_TARGET);
  link.SetJoints({1500, 1500, 1500, 1500, 1500});
  ps = link.Run(0.3);
  ASSERT_TRUE(mearm_ack_unpack(Link::Find(ps, MEARM_MSG_ACK), &a));
  EXPECT_EQ(a.status, MEARM_STATUS_NOT_ARMED);
  EXPECT_EQ(Edges(link.sim), 0);  // 0.4 s powered, a target known, not armed: no pulse at all
}

TEST(Firmware, ArmedPulsesAreTheCommandedWidthsEvery20Ms) {
  Link link;
  link.ArmAt({1000, 1250, 1500, 1750, 2000});
  link.Run(0.2);
  const double expected[] = {1000, 1250, 1500, 1750, 2000};
  for (int j = 0; j < 5; ++j) {
    const auto& p = link.sim.pulses(j);
    ASSERT_GE(p.size(), 9u) << j;
    for (const Pulse& q : p) EXPECT_NEAR(q.width_us, expected[j], 1.0) << j;
    EXPECT_NEAR(p.back().rise_s - p[p.size() - 2].rise_s, 0.020, 2e-6) << j;
  }
}

// Frames back to back at the wire's full rate: every one answered, none
// dropped while a STATE goes out (the transmit ring), and the pulses keep
// their widths to a quarter of a microsecond with the UART busy both ways.
TEST(Firmware, FramesStreamedBackToBackAreAllAnsweredAndThePulsesKeepTheirWidths) {
  Link link;
  link.ArmAt({1000, 1250, 1500, 1750, 2000});
  const uint8_t first = link.seq;
  for (int i = 0; i < 150; ++i) link.SetJoints({1000, 1250, 1500, 1750, 2000});  // 2.6 kB: 0.22 s on the wire
  const auto ps = link.Run(0.35);
  std::vector<bool> acked(150, false);
  for (const mearm_packet& p : ps) {
    mearm_ack a;
    if (p.type == MEARM_MSG_ACK && mearm_ack_unpack(&p, &a)) acked[static_cast<uint8_t>(a.seq - first)] = true;
  }
  EXPECT_EQ(std::count(acked.begin(), acked.end(), true), 150);
  mearm_state s{};
  ASSERT_TRUE(mearm_state_unpack(Link::Last(ps, MEARM_MSG_STATE), &s));
  EXPECT_EQ(s.overrun_errors, 0);
  EXPECT_EQ(s.framing_errors, 0);
  EXPECT_EQ(link.bad_frames, 0);
  const double expected[] = {1000, 1250, 1500, 1750, 2000};
  for (int j = 0; j < 5; ++j) {
    const auto& p = link.sim.pulses(j);
    ASSERT_GE(p.size(), 16u) << j;
    for (const Pulse& q : p) EXPECT_NEAR(q.width_us, expected[j], 0.25) << j;  // two CPU cycles
  }
}

TEST(Firmware, OutOfRangeCommandsAreClampedAndSlewLimited) {
  Link link;
  link.Run(0.02);
  link.SetJoints({1500, 1500, 1500, 1500, 1500});
  link.Send(MEARM_MSG_ARM);
  link.Run(0.1);
  link.SetJoints({100, 3000, 1500, 60000, 0});
  const auto ps = link.Run(0.02);
  mearm_ack a{};
  ASSERT_TRUE(mearm_ack_unpack(Link::Last(ps, MEARM_MSG_ACK), &a));
  EXPECT_EQ(a.status, MEARM_STATUS_CLAMPED);
  EXPECT_EQ(a.clamped_mask, 0b11011);
  link.sim.ClearPulses();
  link.Run(0.1);  // 5 frames: at most 80 us a frame toward the target
  const auto& base = link.sim.pulses(0);
  ASSERT_GE(base.size(), 4u);
  for (std::size_t k = 1; k < base.size(); ++k) EXPECT_LE(std::abs(base[k].width_us - base[k - 1].width_us), 81.0);
  link.Run(1.0);
  link.sim.ClearPulses();
  link.Run(0.05);
  EXPECT_NEAR(link.sim.pulses(0).back().width_us, 600, 1.0);   // clamped to the base's minimum
  EXPECT_NEAR(link.sim.pulses(1).back().width_us, 2400, 1.0);  // and the shoulder's maximum
  EXPECT_NEAR(link.sim.pulses(3).back().width_us, 2300, 1.0);
  EXPECT_NEAR(link.sim.pulses(4).back().width_us, 900, 1.0);
}

TEST(Firmware, HoldsAt250MsAndDetachesAt2SOnLinkLoss) {
  Link link;
  link.Run(0.02);
  link.SetJoints({1500, 1500, 1500, 1500, 1500});
  link.Send(MEARM_MSG_ARM);
  link.Run(0.05);
  link.SetJoints({2000, 1500, 1500, 1500, 1500});  // the last frame; the link goes quiet
  const double quiet_from = link.sim.time_s();
  auto ps = link.Run(0.2);
  mearm_state s{};
  ASSERT_TRUE(mearm_state_unpack(Link::Last(ps, MEARM_MSG_STATE), &s));
  EXPECT_FALSE(s.flags & MEARM_FLAG_HOLDING);  // 0.2 s: still moving
  ps = link.Run(0.2);
  ASSERT_TRUE(mearm_state_unpack(Link::Last(ps, MEARM_MSG_STATE), &s));
  EXPECT_TRUE(s.flags & MEARM_FLAG_HOLDING);  // 0.4 s: holding
  EXPECT_TRUE(s.flags & MEARM_FLAG_ARMED);
  const uint16_t held = s.applied_us[0];
  EXPECT_EQ(held, 2000);  // the last command, reached (500 us at 80 us a frame) before the hold
  ps = link.Run(1.0);
  ASSERT_TRUE(mearm_state_unpack(Link::Last(ps, MEARM_MSG_STATE), &s));
  EXPECT_EQ(s.applied_us[0], held);
  EXPECT_GT(Edges(link.sim), 0);
  link.Run(0.7);  // past 2 s
  ps = link.Run(0.2);
  ASSERT_TRUE(mearm_state_unpack(Link::Last(ps, MEARM_MSG_STATE), &s));
  EXPECT_TRUE(s.flags & MEARM_FLAG_DETACHED);
  EXPECT_FALSE(s.flags & MEARM_FLAG_ARMED);
  const double last_edge = link.sim.last_edge_s();
  EXPECT_NEAR(last_edge - quiet_from, 2.0, 0.03);  // the pulses stopped 2 s after the last frame
  link.Run(0.3);
  EXPECT_EQ(link.sim.last_edge_s(), last_edge);
}

TEST(Firmware, TheWatchdogResetsAStalledLoop) {
  Link link;
  link.Run(0.02);
  link.Send(0x7F);  // the test build's hook: the main loop stops
  const auto ps = link.Run(0.5);
  const mearm_packet* hello = Link::Find(ps, MEARM_MSG_HELLO);
  ASSERT_NE(hello, nullptr) << "no HELLO after the stall: no watchdog reset";
  mearm_hello h{};
  ASSERT_TRUE(mearm_hello_unpack(hello, &h));
  EXPECT_TRUE(h.reset_cause & 8) << static_cast<int>(h.reset_cause);  // WDRF
}

TEST(Firmware, CorruptFramesAreCountedAndIgnored) {
  Link link;
  link.Run(0.02);
  link.SetJoints({1500, 1500, 1500, 1500, 1500});
  link.Run(0.02);
  uint8_t frame[MEARM_MAX_FRAME];
  const uint8_t payload[10] = {0xDC, 0x05, 0xDC, 0x05, 0xDC, 0x05, 0xDC, 0x05, 0xDC, 0x05};
  const size_t n = mearm_frame_encode(MEARM_MSG_SET_JOINTS, 9, payload, 10, frame, sizeof frame);
  Bytes bad(frame, frame + n);
  bad[3] ^= 0x40;  // a flipped bit
  link.sim.Send(bad);
  link.sim.Send({0x05, 0x01, 0x00});  // malformed COBS
  const auto ps = link.Run(0.2);
  EXPECT_EQ(Link::Find(ps, MEARM_MSG_ACK), nullptr);  // neither was answered
  mearm_state s{};
  ASSERT_TRUE(mearm_state_unpack(Link::Last(ps, MEARM_MSG_STATE), &s));
  EXPECT_EQ(s.crc_errors, 1);
  EXPECT_EQ(s.framing_errors, 1);
}

}  // namespace
}  // namespace mearm::hil
