#include "rescue_drivers/serial_port.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

namespace rescue_drivers {

namespace {
speed_t speedOf(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 230400: return B230400;
    case 460800: return B460800;
    case 921600: return B921600;
    default: return B115200;
  }
}
}  // namespace

bool SerialPort::open(const std::string& path, int baud, std::string* error) {
  close();
  fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (fd_ < 0) {
    if (error) *error = path + ": " + std::strerror(errno);
    return false;
  }
  termios t{};
  if (tcgetattr(fd_, &t) == 0) {
    cfmakeraw(&t);
    cfsetispeed(&t, speedOf(baud));
    cfsetospeed(&t, speedOf(baud));
    t.c_cflag |= CLOCAL | CREAD;
    t.c_cc[VMIN] = 0;
    t.c_cc[VTIME] = 0;
    tcsetattr(fd_, TCSANOW, &t);
  }
  flushInput();
  return true;
}

void SerialPort::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

int SerialPort::read(char* buffer, int size, int timeout_ms, std::string* error) {
  if (fd_ < 0) return -1;
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r == 0) return 0;
  if (r < 0) return errno == EINTR ? 0 : -1;
  if (p.revents & (POLLHUP | POLLERR | POLLNVAL)) {
    if (error) *error = "device hung up";
    close();
    return -1;
  }
  const ssize_t n = ::read(fd_, buffer, size);
  if (n > 0) return static_cast<int>(n);
  if (n < 0 && (errno == EAGAIN || errno == EINTR)) return 0;
  if (error) *error = n == 0 ? "end of file" : std::strerror(errno);
  close();
  return -1;
}

bool SerialPort::write(const std::string& data, std::string* error) {
  size_t done = 0;
  while (fd_ >= 0 && done < data.size()) {
    const ssize_t n = ::write(fd_, data.data() + done, data.size() - done);
    if (n > 0) {
      done += n;
    } else if (n < 0 && (errno == EAGAIN || errno == EINTR)) {
      pollfd p{fd_, POLLOUT, 0};
      if (::poll(&p, 1, 100) <= 0) break;
    } else {
      if (error) *error = std::strerror(errno);
      close();
      return false;
    }
  }
  if (done < data.size()) {
    if (error) *error = "write timed out";
    return false;
  }
  return true;
}

void SerialPort::flushInput() {
  if (fd_ >= 0) tcflush(fd_, TCIFLUSH);
}

bool PseudoTerminal::plug(std::string* error) {
  unplug();
  master_ = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (master_ < 0 || grantpt(master_) != 0 || unlockpt(master_) != 0) {
    if (error) *error = std::string("pseudo-terminal: ") + std::strerror(errno);
    unplug();
    return false;
  }
  const char* slave = ptsname(master_);
  termios t{};
  const int s = ::open(slave, O_RDWR | O_NOCTTY);
  if (s >= 0) {
    // Raw on the slave side too, so that the line discipline does not echo or translate the device's bytes.
    if (tcgetattr(s, &t) == 0) {
      cfmakeraw(&t);
      tcsetattr(s, TCSANOW, &t);
    }
    ::close(s);
  }
  ::unlink(link_.c_str());
  if (::symlink(slave, link_.c_str()) != 0) {
    if (error) *error = link_ + ": " + std::strerror(errno);
    unplug();
    return false;
  }
  return true;
}

void PseudoTerminal::unplug() {
  if (master_ >= 0) {
    ::unlink(link_.c_str());
    ::close(master_);
  }
  master_ = -1;
}

int PseudoTerminal::read(char* buffer, int size, int timeout_ms) {
  if (master_ < 0) return -1;
  pollfd p{master_, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r <= 0) return r < 0 && errno != EINTR ? -1 : 0;
  if (p.revents & POLLHUP) return 0;  // no driver has the slave open (yet)
  const ssize_t n = ::read(master_, buffer, size);
  if (n > 0) return static_cast<int>(n);
  return (n < 0 && (errno == EAGAIN || errno == EINTR || errno == EIO)) ? 0 : -1;
}

bool PseudoTerminal::write(const std::string& data) {
  if (master_ < 0) return false;
  size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(master_, data.data() + done, data.size() - done);
    if (n > 0)
      done += n;
    else if (n < 0 && (errno == EAGAIN || errno == EINTR)) {
      pollfd p{master_, POLLOUT, 0};
      if (::poll(&p, 1, 50) <= 0) return false;  // nobody reads: drop, as a device's buffer overflows
    } else {
      return false;
    }
  }
  return true;
}

}  // namespace rescue_drivers
