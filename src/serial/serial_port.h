#pragma once
/// @file
/// A serial port through termios (raw 8N1), and a pseudo-terminal pair for
/// bridging a simulated UART to it. Errors name the port and the fix.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "backend/arm_backend.h"

namespace mearm::serial {

/// Opening, configuring or using a port failed (a BackendError: the
/// controller reports it as a backend failure).
class SerialError : public backend::BackendError {
 public:
  using backend::BackendError::BackendError;
};

class SerialPort {
 public:
  /// Opens `path` raw at `baud` (9600…230400), exclusively. Throws SerialError:
  /// missing ("no such port"), busy (another program has it), no permission
  /// (the dialout group), not a terminal, unsupported baud.
  SerialPort(const std::string& path, int baud);
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  void Write(const std::vector<uint8_t>& bytes);
  /// Bytes available now, waiting at most timeout_ms for the first (0: none).
  std::vector<uint8_t> Read(int timeout_ms);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

/// A pseudo-terminal: the slave is a path a SerialPort opens like a board's;
/// the master is what a simulated UART reads and writes, without blocking.
class Pty {
 public:
  Pty();
  ~Pty();
  Pty(const Pty&) = delete;
  Pty& operator=(const Pty&) = delete;
  const std::string& slave_path() const { return slave_path_; }
  void Write(const std::vector<uint8_t>& bytes);
  /// Writes what fits now and drops the rest, as a UART's bytes are lost
  /// with nobody listening; returns how many were written.
  std::size_t Offer(const std::vector<uint8_t>& bytes);
  std::vector<uint8_t> Read();  ///< whatever is there, never waits

 private:
  int master_ = -1, slave_keepalive_ = -1;
  std::string slave_path_;
};

}  // namespace mearm::serial
