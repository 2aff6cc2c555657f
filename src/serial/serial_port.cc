#include "serial/serial_port.h"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <sys/file.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace mearm::serial {

namespace {

speed_t BaudConstant(int baud, const std::string& path) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    default:
      throw SerialError(path + ": baud " + std::to_string(baud) + " is not supported (9600, 19200, 38400, 57600, 115200, 230400)");
  }
}

void MakeRaw(int fd, speed_t speed, const std::string& path) {
  termios t{};
  if (tcgetattr(fd, &t) != 0) throw SerialError(path + ": not a serial port (" + std::strerror(errno) + ")");
  cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~(CSTOPB | CRTSCTS);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  cfsetispeed(&t, speed);
  cfsetospeed(&t, speed);
  if (tcsetattr(fd, TCSANOW, &t) != 0) throw SerialError(path + ": cannot configure it (" + std::strerror(errno) + ")");
}

// Writes every byte to a non-blocking fd, waiting for room; `what` names it in errors.
void WriteAll(int fd, const std::vector<uint8_t>& bytes, const std::string& what) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = write(fd, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && errno != EAGAIN && errno != EINTR) {
      throw SerialError(what + ": write failed (" + std::strerror(errno) + "): was the board unplugged?");
    } else {
      pollfd p{fd, POLLOUT, 0};
      poll(&p, 1, 10);
    }
  }
}

}  // namespace

SerialPort::SerialPort(const std::string& path, int baud) : path_(path) {
  const speed_t speed = BaudConstant(baud, path);
  fd_ = open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    const int e = errno;
    if (e == ENOENT) throw SerialError(path + ": no such port: is the board plugged in? (--port, e.g. /dev/ttyACM0)");
    if (e == EACCES) throw SerialError(path + ": permission denied: add yourself to the dialout group (then log in again)");
    if (e == EBUSY) throw SerialError(path + ": busy: another program has the port open (a serial monitor?)");
    throw SerialError(path + ": cannot open it (" + std::strerror(e) + ")");
  }
  if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    close(fd_);
    fd_ = -1;
    throw SerialError(path + ": busy: another program has the port open (a serial monitor?)");
  }
  try {
    MakeRaw(fd_, speed, path);
  } catch (...) {
    close(fd_);
    fd_ = -1;
    throw;
  }
  tcflush(fd_, TCIOFLUSH);
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) close(fd_);
}

void SerialPort::Write(const std::vector<uint8_t>& bytes) { WriteAll(fd_, bytes, path_); }

std::vector<uint8_t> SerialPort::Read(int timeout_ms) {
  std::vector<uint8_t> out;
  pollfd p{fd_, POLLIN, 0};
  if (poll(&p, 1, timeout_ms) <= 0) return out;
  if (p.revents & (POLLERR | POLLHUP | POLLNVAL)) {
    throw SerialError(path_ + ": the port went away: was the board unplugged?");
  }
  uint8_t buf[256];
  for (;;) {
    const ssize_t n = read(fd_, buf, sizeof buf);
    if (n <= 0) break;
    out.insert(out.end(), buf, buf + n);
  }
  return out;
}

Pty::Pty() {
  int slave = -1;
  char name[256] = {};
  if (openpty(&master_, &slave, name, nullptr, nullptr) != 0) {
    throw SerialError(std::string("cannot make a pseudo-terminal (") + std::strerror(errno) + ")");
  }
  slave_path_ = name;
  termios t{};
  tcgetattr(slave, &t);
  cfmakeraw(&t);
  tcsetattr(slave, TCSANOW, &t);
  slave_keepalive_ = slave;  // held open so the master never sees a hang-up between opens
  fcntl(master_, F_SETFL, fcntl(master_, F_GETFL) | O_NONBLOCK);
}

Pty::~Pty() {
  if (slave_keepalive_ >= 0) close(slave_keepalive_);
  if (master_ >= 0) close(master_);
}

void Pty::Write(const std::vector<uint8_t>& bytes) { WriteAll(master_, bytes, "pty " + slave_path_); }

std::size_t Pty::Offer(const std::vector<uint8_t>& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = write(master_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      break;  // full (EAGAIN) or gone: the rest is lost
    }
  }
  return done;
}

std::vector<uint8_t> Pty::Read() {
  std::vector<uint8_t> out;
  uint8_t buf[256];
  for (;;) {
    const ssize_t n = read(master_, buf, sizeof buf);
    if (n <= 0) break;
    out.insert(out.end(), buf, buf + n);
  }
  return out;
}

}  // namespace mearm::serial
