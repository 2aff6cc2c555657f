// The serial link under hardware-in-the-loop: the real firmware in simavr,
// the serial backend over a pty at 115200 baud. Times are simulated (the
// MCU's clock) and reported as counters, against the 20 ms servo frame the
// link has to keep up with; the benchmark's own time is the wall cost.
#include <benchmark/benchmark.h>

#include "hil/hil_backend.h"
#include "protocol/protocol.h"

namespace {

using namespace mearm;

constexpr double kServoFrameS = 0.020;  // 50 Hz

// One SET_JOINTS and its ACK, as the controller streams them.
void BM_Hil_SetJointsRoundTrip(benchmark::State& state) {
  hil::HilRig rig(hil::DefaultFirmwareElf(), nullptr, {}, serial::DefaultCalibration());
  serial::SerialOptions o;
  o.poll_s = 0.0001;  // read the link every 0.1 ms of simulated time
  serial::SerialBackend link(rig.port(), serial::DefaultCalibration(), o, &rig);
  link.Connect();
  link.Arm({120, 93, -132, 30, 60});
  double deg = 120;
  for (auto _ : state) {
    deg = deg > 100 ? deg - 0.1 : 120;
    link.Send({deg, 93, -132, 30, 60});
  }
  const serial::LinkStats& s = link.stats();
  const double mean_s = s.MeanRoundTripS();
  state.counters["sim_round_trip_ms"] = 1e3 * mean_s;
  state.counters["sim_max_round_trip_ms"] = 1e3 * s.max_round_trip_s;
  state.counters["servo_frames_per_round_trip"] = mean_s / kServoFrameS;
  state.counters["retries"] = s.retries;
}
BENCHMARK(BM_Hil_SetJointsRoundTrip)->Unit(benchmark::kMillisecond);

// SET_JOINTS frames back to back, as fast as 115200 baud carries them: how
// many the firmware takes (and acknowledges) per simulated second.
void BM_Hil_SetJointsFrameRate(benchmark::State& state) {
  const int frames = 200;
  double rate = 0;
  int acked = 0;
  for (auto _ : state) {
    hil::HilRig rig(hil::DefaultFirmwareElf(), nullptr, {}, serial::DefaultCalibration());
    serial::SerialPort port(rig.port(), 115200);
    rig.Sleep(0.05);  // past the HELLO
    port.Read(0);
    std::vector<uint8_t> burst;
    for (int i = 0; i < frames; ++i) {
      uint8_t payload[MEARM_SET_JOINTS_BYTES], frame[MEARM_MAX_FRAME];
      mearm_set_joints s;
      for (auto& p : s.pulse_us) p = static_cast<uint16_t>(1400 + i % 200);
      const size_t n = mearm_frame_encode(MEARM_MSG_SET_JOINTS, static_cast<uint8_t>(i), payload,
                                          mearm_set_joints_pack(&s, payload), frame, sizeof frame);
      burst.insert(burst.end(), frame, frame + n);
    }
    const double t0 = rig.Now();
    port.Write(burst);
    std::vector<uint8_t> pending;
    acked = 0;
    double last_ack_s = t0;
    while (rig.Now() - t0 < 2.0 && acked < frames) {
      rig.Sleep(0.0005);
      for (uint8_t b : port.Read(0)) {
        if (b != 0) {
          pending.push_back(b);
          continue;
        }
        mearm_packet p;
        if (mearm_frame_decode(pending.data(), pending.size(), &p) == MEARM_DECODE_OK && p.type == MEARM_MSG_ACK) {
          ++acked;
          last_ack_s = rig.Now();
        }
        pending.clear();
      }
    }
    rate = acked / (last_ack_s - t0);
  }
  state.counters["frames_acked"] = acked;
  state.counters["sim_frames_per_s"] = rate;
  state.counters["x_servo_frame_rate"] = rate * kServoFrameS;
  state.counters["wire_limit_frames_per_s"] = 115200.0 / 10 / 18;  // 18 bytes a SET_JOINTS frame, 10 bits a byte
}
BENCHMARK(BM_Hil_SetJointsFrameRate)->Unit(benchmark::kMillisecond)->Iterations(1);

// The host's cost of one frame: encode, then decode.
void BM_Protocol_EncodeDecodeSetJoints(benchmark::State& state) {
  mearm_set_joints s{{1500, 1400, 1300, 1200, 1100}};
  uint8_t payload[MEARM_SET_JOINTS_BYTES], frame[MEARM_MAX_FRAME];
  const uint8_t len = mearm_set_joints_pack(&s, payload);
  mearm_packet p;
  for (auto _ : state) {
    const size_t n = mearm_frame_encode(MEARM_MSG_SET_JOINTS, 1, payload, len, frame, sizeof frame);
    benchmark::DoNotOptimize(mearm_frame_decode(frame, n - 1, &p));
  }
}
BENCHMARK(BM_Protocol_EncodeDecodeSetJoints);

}  // namespace

BENCHMARK_MAIN();
