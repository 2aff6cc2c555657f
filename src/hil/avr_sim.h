#pragma once
/// @file
/// The real firmware ELF running in simavr (an ATmega328P at 16 MHz): its
/// UART as a byte stream, and the pulse every servo pin gives, measured from
/// the pin's edges in simulated time. The hardware-in-the-loop harness and
/// the firmware tests both stand on it.

#include <cstdint>
#include <deque>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

struct avr_t;
struct avr_irq_t;

namespace mearm::hil {

class HilError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One servo pulse: when it rose and how long it was high.
struct Pulse {
  double rise_s = 0.0;
  double width_us = 0.0;
};

class AvrSim {
 public:
  static constexpr int kServoPins = 5;  ///< PD2..PD6 (Uno D2..D6)

  /// Loads `elf_path`; throws HilError naming the file when it cannot.
  explicit AvrSim(const std::string& elf_path);
  ~AvrSim();
  AvrSim(const AvrSim&) = delete;
  AvrSim& operator=(const AvrSim&) = delete;

  /// Runs the MCU for `seconds` of simulated time. Throws HilError when the
  /// core stops or crashes (its clock would stand still).
  void RunFor(double seconds);
  double time_s() const;
  /// True once the core stopped or crashed (simavr's own states).
  bool stopped() const;

  /// Bytes to the MCU's RX pin, delivered at the baud rate as its UART takes them.
  void Send(const std::vector<uint8_t>& bytes);
  /// Bytes the MCU sent since the last call.
  std::vector<uint8_t> TakeOutput();

  /// Every pulse of servo `joint` since the last ClearPulses.
  const std::vector<Pulse>& pulses(int joint) const { return pulses_.at(static_cast<std::size_t>(joint)); }
  void ClearPulses();
  /// Time of the last edge on any servo pin (-1 when none).
  double last_edge_s() const { return last_edge_s_; }

 private:
  std::string elf_path_;
  static void OnUartOut(::avr_irq_t*, uint32_t value, void* self);
  static void OnXon(::avr_irq_t*, uint32_t value, void* self);
  static void OnXoff(::avr_irq_t*, uint32_t value, void* self);
  static void OnPin(::avr_irq_t* irq, uint32_t value, void* self);
  void Feed();

  avr_t* avr_ = nullptr;
  ::avr_irq_t* uart_in_ = nullptr;
  bool xon_ = true;
  std::deque<uint8_t> to_mcu_;
  std::vector<uint8_t> from_mcu_;
  std::vector<std::vector<Pulse>> pulses_;
  std::vector<double> rise_s_;
  std::vector<::avr_irq_t*> pin_irq_;
  double last_edge_s_ = -1.0;
};

}  // namespace mearm::hil
