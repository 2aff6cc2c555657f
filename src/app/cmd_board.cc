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
#include "config/paths.h"
#include "trial/model_files.h"
#ifdef MEARM_HAVE_HIL
#include "hil/elf_check.h"
#include "hil/virtual_board.h"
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

ExitCode RunBoard(const BoardArgs& a) {
#ifndef MEARM_HAVE_HIL
  (void)a;
  throw UsageError("board: not in this build: install gcc-avr, avr-libc and libsimavr-dev, then rebuild");
#else
  if (a.seconds < 0) throw UsageError("board: --seconds must be 0 (until Ctrl-C) or positive");
  const std::string elf = a.firmware.empty() ? hil::DefaultFirmwareElf() : a.firmware;
  if (!std::filesystem::exists(elf)) throw UsageError("board: --firmware " + elf + ": no such file");
  try {
    hil::CheckAvrElf(elf);
  } catch (const hil::HilError& e) {
    throw UsageError(std::string("board: --firmware ") + e.what());
  }
  std::unique_ptr<hil::VirtualBoard> board;
  try {
    board = std::make_unique<hil::VirtualBoard>(elf, a.link);
  } catch (const hil::HilError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
  std::cout << "mearm board: the firmware in simavr, its UART on " << board->port()
            << "\n  connect: mearm sort --backend serial --port " << board->port() << " --camera <frames>\n"
            << std::flush;
  // Ctrl-C and SIGTERM stop the board (a stop source a signal can reach through a flag).
  struct sigaction sa {};
  sa.sa_handler = OnBoardSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::stop_source stop;
  std::jthread watcher([&stop](std::stop_token done) {
    while (!done.stop_requested() && !g_board_stop) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    stop.request_stop();
  });
  board->Run(stop.get_token(), a.seconds);
  watcher.request_stop();
  std::cout << "mearm board: stopped after " << board->seconds() << " s (" << board->dropped_bytes()
            << " bytes sent while no host listened)\n";
  return ExitCode::kOk;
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
