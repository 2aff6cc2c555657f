// `mearm board`: a virtual Uno. The firmware ELF runs in simavr on the wall
// clock, its UART on a pty that `mearm sort --backend serial --port <pty>`
// (or `mearm calibrate --backend serial`) opens as it would /dev/ttyACM0:
// the whole hardware path, camera replay included, without a board.
#include <chrono>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <thread>

#include "app/cli_common.h"
#include "config/servo_calibration.h"
#ifdef MEARM_HAVE_HIL
#include "hil/hil_backend.h"
#endif

namespace mearm::app {

namespace {

struct BoardArgs {
  std::string firmware;
  std::string link;
  double seconds = 0;
};

volatile std::sig_atomic_t g_board_stop = 0;
void OnBoardSignal(int) { g_board_stop = 1; }

int RunBoard(const BoardArgs& a) {
#ifndef MEARM_HAVE_HIL
  (void)a;
  throw UsageError("board: not in this build: install gcc-avr, avr-libc and libsimavr-dev, then rebuild");
#else
  if (a.seconds < 0) throw UsageError("board: --seconds must be 0 (until Ctrl-C) or positive");
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!a.link.empty() && fs::exists(fs::symlink_status(a.link, ec)) && !fs::is_symlink(fs::symlink_status(a.link, ec))) {
    throw UsageError("board: --link " + a.link + " exists and is not a link: name a new path");
  }
  hil::HilRig rig(a.firmware.empty() ? hil::DefaultFirmwareElf() : a.firmware, nullptr, {},
                  serial::DefaultCalibration());
  if (!a.link.empty()) {
    fs::remove(a.link, ec);
    fs::create_symlink(rig.port(), a.link, ec);
    if (ec) throw UsageError("board: --link " + a.link + ": cannot make the link (" + ec.message() + ")");
  }
  std::cout << "mearm board: the firmware in simavr, its UART on " << rig.port();
  if (!a.link.empty()) std::cout << " (linked as " << a.link << ")";
  std::cout << "\n  connect: mearm sort --backend serial --port " << (a.link.empty() ? rig.port() : a.link)
            << " --camera <frames>\n" << std::flush;
  struct sigaction sa {};
  sa.sa_handler = OnBoardSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  // The MCU's clock kept at the wall clock's pace, a millisecond at a time.
  const auto t0 = std::chrono::steady_clock::now();
  while (!g_board_stop && (a.seconds == 0 || rig.Now() < a.seconds)) {
    rig.Sleep(0.001);
    const auto due = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                              std::chrono::duration<double>(rig.Now()));
    std::this_thread::sleep_until(due);
  }
  if (!a.link.empty()) fs::remove(a.link, ec);
  std::cout << "mearm board: stopped after " << rig.Now() << " s (" << rig.dropped_bytes()
            << " bytes sent while no host listened)\n";
  return kExitOk;
#endif
}

}  // namespace

void RegisterBoardCommands(CLI::App& app, const GlobalOptions&, CommandBody* selected) {
  auto a = std::make_shared<BoardArgs>();
  CLI::App* board = app.add_subcommand(
      "board", "A virtual Uno: the firmware ELF in simavr on the wall clock, its UART on a pty for --backend serial");
  board->add_option("--firmware", a->firmware, "The firmware ELF (default: the build's firmware/mearm_fw.elf)");
  board->add_option("--link", a->link, "Also make this path a link to the pty (a stable --port)");
  board->add_option("--seconds", a->seconds, "Stop after this long (default 0: until Ctrl-C)");
  board->callback([a, selected] { *selected = [a] { return RunBoard(*a); }; });
}

}  // namespace mearm::app
