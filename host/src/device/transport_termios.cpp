// SPDX-License-Identifier: MIT
// POSIX termios transport, for pseudo-terminals and plain ttys.
#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "headkit/device/transport.hpp"

namespace headkit::device {
namespace {

speed_t speed_of(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 921600: return B921600;
    default: throw InvalidArgument("unsupported baud rate " + std::to_string(baud));
  }
}

class TtyTransport : public Transport {
 public:
  TtyTransport(const std::string& path, int baud) : name_(path) {
    const speed_t s = speed_of(baud);  // before opening: a bad rate leaves no descriptor behind
    fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) {
      const int e = errno;
      throw PortUnavailable(path, std::strerror(e), e);
    }
    termios t{};
    if (::tcgetattr(fd_, &t) != 0) {
      const int e = errno;
      ::close(fd_);
      throw PortUnavailable(path, std::string("not a terminal (") + std::strerror(e) + ")", e);
    }
    ::cfmakeraw(&t);
    t.c_cflag |= CLOCAL | CREAD;
    t.c_cc[VMIN] = 0;
    t.c_cc[VTIME] = 0;
    ::cfsetispeed(&t, s);
    ::cfsetospeed(&t, s);
    ::tcsetattr(fd_, TCSANOW, &t);
  }
  ~TtyTransport() override { ::close(fd_); }

  std::size_t read(uint8_t* buffer, std::size_t size, int timeout_ms) override {
    pollfd p{fd_, POLLIN, 0};
    const int r = ::poll(&p, 1, timeout_ms);
    if (r < 0 && errno != EINTR) throw DeviceLost(name_ + ": " + std::strerror(errno));
    if (r <= 0) return 0;
    if (p.revents & (POLLHUP | POLLERR | POLLNVAL)) {
      if (!(p.revents & POLLIN)) throw DeviceLost(name_ + ": the other end hung up");
    }
    const ssize_t n = ::read(fd_, buffer, size);
    if (n < 0) {
      if (errno == EAGAIN || errno == EINTR) return 0;
      throw DeviceLost(name_ + ": " + std::strerror(errno));
    }
    if (n == 0 && (p.revents & POLLHUP)) throw DeviceLost(name_ + ": the other end hung up");
    return static_cast<std::size_t>(n);
  }

  void write(const uint8_t* bytes, std::size_t size) override {
    std::size_t done = 0;
    while (done < size) {
      const ssize_t n = ::write(fd_, bytes + done, size - done);
      if (n < 0) {
        if (errno == EAGAIN || errno == EINTR) {
          pollfd p{fd_, POLLOUT, 0};
          ::poll(&p, 1, 100);
          continue;
        }
        throw DeviceLost(name_ + ": " + std::strerror(errno));
      }
      done += static_cast<std::size_t>(n);
    }
  }

  const std::string& name() const override { return name_; }

 private:
  std::string name_;
  int fd_ = -1;
};

}  // namespace

std::unique_ptr<Transport> open_tty(const std::string& path, int baud) {
  return std::make_unique<TtyTransport>(path, baud);
}

std::unique_ptr<Transport> open_port(const std::string& name, int baud) {
  if (name.rfind("/dev/pts/", 0) == 0) return open_tty(name, baud);
  for (const PortInfo& p : list_ports()) {
    if (p.name == name) return open_serial_port(name, baud);
  }
  return open_tty(name, baud);  // not a port libserialport knows: try it as a tty
}

}  // namespace headkit::device
