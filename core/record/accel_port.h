#pragma once

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>

namespace digihead {

/// A character stream of text lines from the accelerometer: a serial device
/// (set to raw 8N1 at the given baud rate), a pseudo-terminal, a FIFO, a plain
/// file or standard input ("-"). Reads never block for longer than the timeout
/// given, so the reading thread can notice a stop request.
class AccelPort {
 public:
  /// @param path  device or file; "-" = standard input
  /// @param baud  bits per second for a terminal device (ignored otherwise);
  ///              one of the standard rates 1200 … 921600
  /// @throws InputError naming the path if it cannot be opened or configured
  AccelPort(const std::filesystem::path& path, int baud);
  ~AccelPort();
  AccelPort(const AccelPort&) = delete;
  AccelPort& operator=(const AccelPort&) = delete;

  /// The next complete line (without its line end), or nullopt when none
  /// arrived within `timeout` or the stream has ended (see ended()).
  std::optional<std::string> readLine(std::chrono::milliseconds timeout);
  /// End of file, or the other side of a terminal hung up.
  bool ended() const { return m_ended; }
  bool isTerminal() const { return m_terminal; }

 private:
  int m_fd = -1;
  bool m_ownsFd = true;
  bool m_terminal = false;
  bool m_ended = false;
  std::string m_buffer;  // bytes received after the last complete line
  std::string m_path;
};

}  // namespace digihead
