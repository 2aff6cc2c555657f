#include "hil/virtual_board.h"

#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <thread>

namespace mearm::hil {

namespace fs = std::filesystem;

VirtualBoard::VirtualBoard(const std::string& firmware_elf, const std::string& link)
    : rig_(firmware_elf, nullptr, {}, serial::DefaultCalibration()), link_(link) {
  if (link_.empty()) return;
  std::error_code ec;
  if (fs::exists(fs::symlink_status(link_, ec)) && !fs::is_symlink(fs::symlink_status(link_, ec))) {
    throw std::runtime_error("board: --link " + link_ + " exists and is not a link: name a new path");
  }
  fs::remove(link_, ec);
  fs::create_symlink(rig_.port(), link_, ec);
  if (ec) throw std::runtime_error("board: --link " + link_ + ": cannot make the link (" + ec.message() + ")");
}

VirtualBoard::~VirtualBoard() {
  std::error_code ec;
  if (!link_.empty()) fs::remove(link_, ec);
}

std::string VirtualBoard::port() const { return link_.empty() ? rig_.port() : link_; }

void VirtualBoard::Run(std::stop_token stop, double seconds) {
  const auto t0 = std::chrono::steady_clock::now();
  const double start_s = rig_.Now();
  while (!stop.stop_requested() && (seconds == 0 || rig_.Now() - start_s < seconds)) {
    rig_.Sleep(0.001);
    const auto due = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                              std::chrono::duration<double>(rig_.Now() - start_s));
    std::this_thread::sleep_until(due);
  }
}

}  // namespace mearm::hil
