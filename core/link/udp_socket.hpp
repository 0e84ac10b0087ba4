#pragma once
/// A small POSIX UDP (IPv4) socket for the RSI link and its controller simulator. Opening,
/// binding and connecting happen at configure time and return a Result; receive() and
/// send() are for the cyclic path: no allocation, no exceptions, status values only.
///
/// Threading: one thread uses a socket at a time (close() only when no call is running).

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "core/common/result.hpp"

namespace hg {

/// A peer's IPv4 address and port (a sockaddr_in, kept opaque to spare the system headers).
struct UdpPeer {
  alignas(8) std::array<unsigned char, 16> storage{};
  unsigned length = 0;
};

enum class UdpStatus {
  Ok,       ///< a datagram arrived
  Timeout,  ///< nothing within the timeout
  Error     ///< the call failed (e.g. ICMP port unreachable on a connected socket); see `error`
};

struct UdpReceive {
  UdpStatus status = UdpStatus::Timeout;
  std::size_t size = 0;              ///< bytes in the buffer
  std::size_t datagram_size = 0;     ///< the datagram's real size (> size: truncated)
  UdpPeer from;                      ///< the sender
  std::int64_t kernel_stamp_ns = 0;  ///< arrival time, CLOCK_REALTIME ns (0: not enabled)
  int error = 0;                     ///< errno for Error
};

class UdpSocket {
 public:
  UdpSocket() = default;
  ~UdpSocket();
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  /// Binds to `address:port` (IPv4 dotted quad or "localhost"; port 0: any free port).
  /// `kernel_timestamps` asks for arrival stamps.
  Result<void> bind(const std::string& address, int port, bool kernel_timestamps = false);
  /// Binds to a free local port and connects to `host:port`; send() then goes there and only
  /// its datagrams are received.
  Result<void> connect(const std::string& host, int port);
  void close();
  bool isOpen() const { return m_fd >= 0; }
  /// The bound local port, 0 when closed.
  int localPort() const;

  /// Waits up to `timeout_s` (0: poll) for one datagram.
  UdpReceive receive(std::span<char> buffer, double timeout_s);
  /// Sends one datagram to `to` (bound sockets) — true when the kernel took all of it.
  bool sendTo(std::span<const char> data, const UdpPeer& to);
  /// Sends one datagram to the connected peer.
  bool send(std::span<const char> data);

 private:
  Result<void> open();

  int m_fd = -1;
};

/// Resolves "a.b.c.d" or a host name (IPv4) and a port into a peer.
Result<UdpPeer> resolveUdpPeer(const std::string& host, int port);
/// "a.b.c.d:port" of a peer.
std::string toString(const UdpPeer& peer);

}  // namespace hg
