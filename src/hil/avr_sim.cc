#include "hil/avr_sim.h"

#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

extern "C" {
#include <simavr/avr_extint.h>
#include <simavr/avr_ioport.h>
#include <simavr/avr_uart.h>
#include <simavr/sim_avr.h>
#include <simavr/sim_elf.h>
#include <simavr/sim_io.h>
}

#include "hil/elf_check.h"

namespace mearm::hil {

namespace {
// simavr's last error or warning line (its logger is process-wide).
std::string& LastSimavrError() {
  static std::string line;
  return line;
}

std::string Hex(unsigned v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%04x", v);
  return buf;
}
}  // namespace

AvrSim::AvrSim(const std::string& elf_path) : elf_path_(elf_path) {
  if (!std::filesystem::exists(elf_path)) {
    throw HilError(elf_path + ": no firmware ELF there (build the project with gcc-avr installed)");
  }
  // simavr logs to stdout, before any core exists too ("Loaded ... .text"):
  // its errors and warnings go to stderr, the rest nowhere (stdout may be
  // the --json a program prints).
  avr_global_logger_set([](avr_t*, const int level, const char* format, va_list ap) {
    if (level > LOG_WARNING) return;
    char line[256];
    std::vsnprintf(line, sizeof line, format, ap);
    LastSimavrError() = line;  // said in the error a crash becomes, not on its own
    while (!LastSimavrError().empty() && (LastSimavrError().back() == '\n' || LastSimavrError().back() == '\r')) {
      LastSimavrError().pop_back();
    }
  });
  CheckAvrElf(elf_path);
  elf_firmware_t fw{};
  if (elf_read_firmware(elf_path.c_str(), &fw) != 0) throw HilError(elf_path + ": simavr cannot read this ELF");
  avr_ = avr_make_mcu_by_name("atmega328p");
  if (!avr_) throw HilError("simavr has no atmega328p core");
  avr_init(avr_);
  avr_->frequency = 16000000;
  avr_->log = 0;  // simavr's console chatter off
  // simavr's default sleep callback waits out a sleeping core in wall time
  // (to run in real time); here simulated time is all that counts.
  avr_->sleep = [](avr_t*, avr_cycle_count_t) {};
  // simavr polls INT0/INT1 (PD2, PD3: two servo pins) every cycle for their
  // low-level trigger, which the firmware never enables (EIMSK = 0): a 60x
  // slowdown for nothing. Edge-only checking keeps every interrupt it uses.
  avr_extint_set_strict_lvl_trig(avr_, 0, 0);
  avr_extint_set_strict_lvl_trig(avr_, 1, 0);
  avr_load_firmware(avr_, &fw);  // copies the image: ours to free
  free(fw.flash);
  free(fw.eeprom);
  free(fw.fuse);
  free(fw.lockbits);

  // The UART as bytes, not console lines.
  uint32_t flags = 0;
  avr_ioctl(avr_, AVR_IOCTL_UART_GET_FLAGS('0'), &flags);
  flags &= ~AVR_UART_FLAG_STDIO;
  avr_ioctl(avr_, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
  uart_in_ = avr_io_getirq(avr_, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
  avr_irq_register_notify(avr_io_getirq(avr_, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT), &AvrSim::OnUartOut, this);
  avr_irq_register_notify(avr_io_getirq(avr_, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XON), &AvrSim::OnXon, this);
  avr_irq_register_notify(avr_io_getirq(avr_, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XOFF), &AvrSim::OnXoff, this);

  pulses_.resize(kServoPins);
  rise_s_.assign(kServoPins, -1.0);
  for (int j = 0; j < kServoPins; ++j) {
    avr_irq_t* irq = avr_io_getirq(avr_, AVR_IOCTL_IOPORT_GETIRQ('D'), 2 + j);
    pin_irq_.push_back(irq);
    avr_irq_register_notify(irq, &AvrSim::OnPin, this);
  }
}

AvrSim::~AvrSim() {
  if (avr_) {
    avr_terminate(avr_);
    free(avr_);
  }
}

double AvrSim::time_s() const { return static_cast<double>(avr_->cycle) / avr_->frequency; }

bool AvrSim::stopped() const { return avr_->state == cpu_Done || avr_->state == cpu_Crashed; }

void AvrSim::RunFor(double seconds) {
  const avr_cycle_count_t n = static_cast<avr_cycle_count_t>(seconds * avr_->frequency);
  const avr_cycle_count_t end = avr_->cycle + n;
  // A sleeping core jumps to its next timer; this one-shot timer makes the
  // jump stop at `end`, so that the caller's clock and the MCU's agree.
  avr_cycle_timer_register(
      avr_, n, [](avr_t*, avr_cycle_count_t, void*) -> avr_cycle_count_t { return 0; }, nullptr);
  while (avr_->cycle < end && !stopped()) {
    Feed();
    avr_run(avr_);
  }
  // A stopped core's clock stands still: every caller waiting on it would spin.
  if (stopped()) {
    throw HilError(elf_path_ + ": the firmware " + (avr_->state == cpu_Crashed ? "crashed" : "stopped") +
                   " in simavr at " + std::to_string(time_s()) + " s (PC 0x" + Hex(avr_->pc) +
                   (avr_->state == cpu_Crashed ? ", an invalid instruction or address" : "") +
                   "): is it the mearm firmware, built for the ATmega328P?");
  }
}

void AvrSim::Send(const std::vector<uint8_t>& bytes) {
  to_mcu_.insert(to_mcu_.end(), bytes.begin(), bytes.end());
  Feed();
}

void AvrSim::Feed() {
  while (xon_ && !to_mcu_.empty()) {
    const uint8_t b = to_mcu_.front();
    to_mcu_.pop_front();
    avr_raise_irq(uart_in_, b);
  }
}

std::vector<uint8_t> AvrSim::TakeOutput() {
  std::vector<uint8_t> out;
  out.swap(from_mcu_);
  return out;
}

void AvrSim::ClearPulses() {
  for (auto& p : pulses_) p.clear();
}

void AvrSim::OnUartOut(avr_irq_t*, uint32_t value, void* self) {
  static_cast<AvrSim*>(self)->from_mcu_.push_back(static_cast<uint8_t>(value));
}
void AvrSim::OnXon(avr_irq_t*, uint32_t, void* self) { static_cast<AvrSim*>(self)->xon_ = true; }
void AvrSim::OnXoff(avr_irq_t*, uint32_t, void* self) { static_cast<AvrSim*>(self)->xon_ = false; }

void AvrSim::OnPin(avr_irq_t* irq, uint32_t value, void* self) {
  AvrSim* s = static_cast<AvrSim*>(self);
  for (int j = 0; j < kServoPins; ++j) {
    if (s->pin_irq_[static_cast<std::size_t>(j)] != irq) continue;
    const double t = s->time_s();
    s->last_edge_s_ = t;
    if (value) {
      s->rise_s_[static_cast<std::size_t>(j)] = t;
    } else if (s->rise_s_[static_cast<std::size_t>(j)] >= 0) {
      const double rise = s->rise_s_[static_cast<std::size_t>(j)];
      s->pulses_[static_cast<std::size_t>(j)].push_back({rise, (t - rise) * 1e6});
      s->rise_s_[static_cast<std::size_t>(j)] = -1.0;
    }
  }
}

}  // namespace mearm::hil
