#include "record/accel_port.h"

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include "common/error.h"

namespace digihead {
namespace {

speed_t speedFor(int baud, const std::string& path) {
  switch (baud) {
    case 1200: return B1200;
    case 2400: return B2400;
    case 4800: return B4800;
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 921600: return B921600;
    default: throw InputError(path, "", "baud rate " + std::to_string(baud) + " is not a standard rate (1200 … 921600)");
  }
}

}  // namespace

AccelPort::AccelPort(const std::filesystem::path& path, int baud) : m_path(path.string()) {
  if (m_path == "-") {
    m_fd = STDIN_FILENO;
    m_ownsFd = false;
  } else {
    // O_NOCTTY: a serial port must not become our controlling terminal.
    m_fd = ::open(m_path.c_str(), O_RDONLY | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (m_fd < 0) throw InputError(m_path, "", std::string("cannot open the accelerometer: ") + std::strerror(errno));
  }
  m_terminal = ::isatty(m_fd) == 1;
  if (m_terminal) {
    termios t{};
    if (::tcgetattr(m_fd, &t) != 0)
      throw InputError(m_path, "", std::string("cannot read the serial settings: ") + std::strerror(errno));
    ::cfmakeraw(&t);  // no echo, no line editing, no CR/LF translation: bytes as sent
    t.c_cflag |= CLOCAL | CREAD;
    t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS);
    t.c_cc[VMIN] = 0;
    t.c_cc[VTIME] = 0;
    const speed_t s = speedFor(baud, m_path);
    ::cfsetispeed(&t, s);
    ::cfsetospeed(&t, s);
    // TCSANOW, not TCSAFLUSH: keep lines the device already sent.
    if (::tcsetattr(m_fd, TCSANOW, &t) != 0)
      throw InputError(m_path, "", std::string("cannot configure the serial port: ") + std::strerror(errno));
  }
}

AccelPort::~AccelPort() {
  if (m_ownsFd && m_fd >= 0) ::close(m_fd);
}

std::optional<std::string> AccelPort::readLine(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (const std::size_t nl = m_buffer.find('\n'); nl != std::string::npos) {
      std::string line = m_buffer.substr(0, nl);
      m_buffer.erase(0, nl + 1);
      return line;
    }
    if (m_ended) {
      if (m_buffer.empty()) return std::nullopt;
      std::string line = std::move(m_buffer);  // a last line without its line end
      m_buffer.clear();
      return line;
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return std::nullopt;
    pollfd p{m_fd, POLLIN, 0};
    const int r = ::poll(&p, 1, static_cast<int>(left.count()));
    if (r < 0) {
      if (errno == EINTR) continue;
      m_ended = true;
      continue;
    }
    if (r == 0) return std::nullopt;
    char chunk[4096];
    const ssize_t n = ::read(m_fd, chunk, sizeof chunk);
    if (n > 0) {
      m_buffer.append(chunk, static_cast<std::size_t>(n));
    } else if (n == 0 || (errno != EAGAIN && errno != EINTR)) {
      // 0 = end of file; EIO = the far side of a pseudo-terminal closed.
      m_ended = true;
    }
  }
}

}  // namespace digihead
