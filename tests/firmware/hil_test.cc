// The unchanged serial backend over a real pty to the real firmware in
// simavr: handshake, arming, commands and their pulses, and the errors a
// user meets (a missing port, a silent board).
#include "hil/hil_backend.h"

#include <vector>

#include <gtest/gtest.h>

#include "serial/serial_port.h"

namespace mearm::hil {
namespace {

TEST(Hil, TheSerialBackendDrivesTheFirmwareOverAPty) {
  HilRig rig(MEARM_FIRMWARE_ELF, nullptr, {}, serial::DefaultCalibration());
  serial::SerialBackend link(rig.port(), serial::DefaultCalibration(), {}, &rig);
  link.Connect();
  EXPECT_EQ(link.hello().firmware_version, 0x0100);
  EXPECT_LT(rig.Now(), 0.1);  // HELLO within 100 ms of reset
  const backend::ServoDegrees home = {120, 93, -132, 30, 60};
  link.Arm(home);
  EXPECT_TRUE(link.armed());
  link.Wait(0.1);
  // θ1 120° → 1500 + 10·30 = 1800 µs; θ3 −132° → 1500 − 420 = 1080 µs; gripper 60° → 1800 µs.
  EXPECT_NEAR(rig.last_pulse_us()[0], 1800, 1.0);
  EXPECT_NEAR(rig.last_pulse_us()[2], 1080, 1.0);
  EXPECT_NEAR(rig.last_pulse_us()[4], 1800, 1.0);
  const backend::ServoDegrees applied = link.Send({100, 93, -132, 30, 200});  // the gripper far out of range
  EXPECT_NEAR(applied[0], 100, 0.05);
  EXPECT_NEAR(applied[4], 90, 0.05);  // clamped to the firmware's 2100 µs, reported back in degrees
  link.Wait(0.5);
  EXPECT_NEAR(rig.last_pulse_us()[0], 1600, 1.0);
  const backend::ServoReadback r = link.Read();
  EXPECT_NEAR(r.measured_deg[0], 100, 0.05);  // from the firmware's STATE
  EXPECT_GT(link.stats().states, 3);
  EXPECT_EQ(link.stats().nacks, 0);
  EXPECT_EQ(link.stats().timeouts, 0);
  // A SET_JOINTS round trip over the pty at 115200 baud: 17 bytes out, 10 back.
  EXPECT_GT(link.stats().last_round_trip_s, 0.0015);
  EXPECT_LT(link.stats().max_round_trip_s, 0.01);
  link.Disarm();
  EXPECT_FALSE(link.armed());
}

TEST(Hil, ABoardThatDidNotResetOnOpenIsAskedForHello) {
  // A board already running (a clone without auto-reset, `mearm board`):
  // its boot HELLO went out before the port was opened, and opening flushes it.
  HilRig rig(MEARM_FIRMWARE_ELF, nullptr, {}, serial::DefaultCalibration());
  rig.Sleep(0.5);
  {
    serial::SerialBackend first(rig.port(), serial::DefaultCalibration(), {}, &rig);
    first.Connect();
    EXPECT_GT(rig.Now(), 0.5 + 1.5 - 1e-3);  // asked after 1.5 s of silence ...
    EXPECT_LT(rig.Now(), 0.5 + 1.5 + 0.02);  // ... and answered at once
    EXPECT_EQ(first.hello().firmware_version, 0x0100);
    first.Arm({90, 90, -90, 0, 30});
    first.Wait(0.2);
    first.Disarm();
  }
  // The next host on the same board: asked again, answered again.
  serial::SerialBackend second(rig.port(), serial::DefaultCalibration(), {}, &rig);
  const double opened = rig.Now();
  second.Connect();
  EXPECT_NEAR(rig.Now() - opened, 1.5, 0.02);
  EXPECT_EQ(second.hello().protocol_version, MEARM_PROTOCOL_VERSION);
}

TEST(Hil, EveryStateReachesTheHookWithTheAppliedPulsesInDegrees) {
  HilRig rig(MEARM_FIRMWARE_ELF, nullptr, {}, serial::DefaultCalibration());
  serial::SerialBackend link(rig.port(), serial::DefaultCalibration(), {}, &rig);
  std::vector<std::pair<double, backend::ServoDegrees>> seen;
  int holding = 0;
  link.SetStateHook([&](const mearm_state& state, double t_s) {
    seen.emplace_back(t_s, link.AppliedDegrees(state));
    holding += (state.flags & MEARM_FLAG_HOLDING) != 0;
  });
  link.Connect();
  link.Arm({100, 80, -100, 10, 40});
  link.Wait(1.0);
  // A STATE every 100 ms (5 servo frames) while there is a target.
  EXPECT_GE(seen.size(), 9u);
  EXPECT_LE(seen.size(), 11u);
  EXPECT_EQ(static_cast<int>(seen.size()), link.stats().states);
  for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_NEAR(seen[i].first - seen[i - 1].first, 0.1, 0.005);
  const backend::ServoDegrees expect = {100, 80, -100, 10, 40};
  for (int j = 0; j < backend::kServoCount; ++j) EXPECT_NEAR(seen.back().second[j], expect[j], 0.05) << "joint " << j;
  // One Wait of a second, four times the hold timeout: the targets were
  // streamed every servo frame, so the firmware never thought the link lost.
  EXPECT_EQ(holding, 0);
  EXPECT_GE(link.stats().acks, 45);
  EXPECT_LE(link.stats().acks, 55);
}

TEST(Hil, AMissingPortAndASilentBoardAreNamed) {
  try {
    serial::SerialBackend link("/dev/ttyNOPE0", serial::DefaultCalibration());
    link.Connect();
    FAIL();
  } catch (const serial::SerialError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/ttyNOPE0: no such port"), std::string::npos) << e.what();
  }
  serial::Pty silent;  // a port with nothing behind it
  serial::SerialOptions o;
  o.hello_timeout_s = 0.3;
  serial::SerialBackend link(silent.slave_path(), serial::DefaultCalibration(), o);
  try {
    link.Connect();
    FAIL();
  } catch (const serial::SerialError& e) {
    EXPECT_NE(std::string(e.what()).find("said nothing"), std::string::npos) << e.what();
  }
  EXPECT_THROW(link.Arm({90, 90, -90, 0, 30}), backend::BackendError);
}

// A scripted board for the backend's own error paths: its clock answers with
// a HELLO of another protocol version the first time the backend waits.
class OtherVersionBoard : public serial::LinkClock {
 public:
  double Now() override { return t_; }
  void Sleep(double dt_s) override {
    t_ += dt_s;
    if (said_) return;
    said_ = true;
    mearm_hello h{};
    h.protocol_version = MEARM_PROTOCOL_VERSION + 1;
    h.joint_count = 5;
    uint8_t payload[MEARM_MAX_PAYLOAD], frame[MEARM_MAX_FRAME];
    const uint8_t n = mearm_hello_pack(&h, payload);
    // The frame's own version byte stays ours: only HELLO's field differs.
    const size_t len = mearm_frame_encode(MEARM_MSG_HELLO, 0, payload, n, frame, sizeof frame);
    pty.Write(std::vector<uint8_t>(frame, frame + len));
  }
  serial::Pty pty;

 private:
  double t_ = 0;
  bool said_ = false;
};

TEST(Hil, ABusyPortIsNamed) {
  serial::Pty pty;
  serial::SerialPort first(pty.slave_path(), 115200);
  try {
    serial::SerialPort second(pty.slave_path(), 115200);
    FAIL();
  } catch (const serial::SerialError& e) {
    EXPECT_NE(std::string(e.what()).find("busy"), std::string::npos) << e.what();
  }
}

TEST(Hil, AnotherProtocolVersionIsRefusedWithTheFix) {
  OtherVersionBoard board;
  serial::SerialBackend link(board.pty.slave_path(), serial::DefaultCalibration(), {}, &board);
  try {
    link.Connect();
    FAIL();
  } catch (const serial::SerialError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("speaks protocol 2, this host 1"), std::string::npos) << what;
    EXPECT_NE(what.find("avrdude"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace mearm::hil
