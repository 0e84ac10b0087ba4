#include "core/link/udp_socket.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>

namespace hg {
namespace {

static_assert(sizeof(sockaddr_in) <= sizeof(UdpPeer::storage));

Error systemError(const std::string& what) {
  return fail(ErrorKind::Io, "", what + ": " + std::strerror(errno));
}

const sockaddr_in& address(const UdpPeer& peer) {
  return *reinterpret_cast<const sockaddr_in*>(peer.storage.data());
}

}  // namespace

Result<UdpPeer> resolveUdpPeer(const std::string& host, int port) {
  if (port < 0 || port > 65535)
    return invalid("port", "port " + std::to_string(port) + " is not in 0..65535");
  sockaddr_in in{};
  in.sin_family = AF_INET;
  in.sin_port = htons(static_cast<std::uint16_t>(port));
  if (host.empty() || host == "*") {
    in.sin_addr.s_addr = htonl(INADDR_ANY);
  } else if (inet_pton(AF_INET, host.c_str(), &in.sin_addr) != 1) {
    addrinfo hints{};
    hints.ai_family = AF_INET;
    hints.ai_socktype = SOCK_DGRAM;
    addrinfo* found = nullptr;
    const int status = getaddrinfo(host.c_str(), nullptr, &hints, &found);
    if (status != 0 || found == nullptr)
      return fail(ErrorKind::NotFound, "",
                  "cannot resolve '" + host + "' as an IPv4 address: " + gai_strerror(status));
    in.sin_addr = reinterpret_cast<const sockaddr_in*>(found->ai_addr)->sin_addr;
    freeaddrinfo(found);
  }
  UdpPeer peer;
  std::memcpy(peer.storage.data(), &in, sizeof in);
  peer.length = sizeof in;
  return peer;
}

std::string toString(const UdpPeer& peer) {
  if (peer.length < sizeof(sockaddr_in)) return "?";
  char text[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &address(peer).sin_addr, text, sizeof text);
  return std::string(text) + ":" + std::to_string(ntohs(address(peer).sin_port));
}

UdpSocket::~UdpSocket() { close(); }

Result<void> UdpSocket::open() {
  close();
  m_fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (m_fd < 0) return systemError("socket");
  return ok();
}

void UdpSocket::close() {
  if (m_fd >= 0) ::close(m_fd);
  m_fd = -1;
}

Result<void> UdpSocket::bind(const std::string& host, int port, bool kernel_timestamps) {
  const Result<UdpPeer> resolved = resolveUdpPeer(host, port);
  if (!resolved) return resolved.error();
  const UdpPeer& local = *resolved;
  if (Result<void> opened = open(); !opened) return opened;
  if (kernel_timestamps) {
    const int on = 1;
    setsockopt(m_fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on);  // best effort
  }
  if (::bind(m_fd, reinterpret_cast<const sockaddr*>(local.storage.data()), local.length) != 0) {
    Error problem = systemError("cannot bind UDP " + toString(local));
    close();
    return problem;
  }
  return ok();
}

Result<void> UdpSocket::connect(const std::string& host, int port) {
  const Result<UdpPeer> resolved = resolveUdpPeer(host, port);
  if (!resolved) return resolved.error();
  const UdpPeer& remote = *resolved;
  if (port == 0) return invalid("port", "port 0 cannot be connected to");
  if (Result<void> opened = open(); !opened) return opened;
  if (::connect(m_fd, reinterpret_cast<const sockaddr*>(remote.storage.data()), remote.length) !=
      0) {
    Error problem = systemError("cannot connect UDP to " + toString(remote));
    close();
    return problem;
  }
  return ok();
}

int UdpSocket::localPort() const {
  if (m_fd < 0) return 0;
  sockaddr_in in{};
  socklen_t length = sizeof in;
  if (getsockname(m_fd, reinterpret_cast<sockaddr*>(&in), &length) != 0) return 0;
  return ntohs(in.sin_port);
}

UdpReceive UdpSocket::receive(std::span<char> buffer, double timeout_s) {
  UdpReceive result;
  if (m_fd < 0) {
    result.status = UdpStatus::Error;
    result.error = EBADF;
    return result;
  }
  pollfd wait{m_fd, POLLIN, 0};
  timespec timeout{};
  if (timeout_s > 0.0 && std::isfinite(timeout_s)) {
    timeout.tv_sec = static_cast<time_t>(timeout_s);
    timeout.tv_nsec = static_cast<long>((timeout_s - static_cast<double>(timeout.tv_sec)) * 1e9);
  }
  const int ready = ppoll(&wait, 1, &timeout, nullptr);
  if (ready == 0 || (ready < 0 && errno == EINTR)) return result;  // Timeout
  if (ready < 0) {
    result.status = UdpStatus::Error;
    result.error = errno;
    return result;
  }
  iovec io{buffer.data(), buffer.size()};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
  msghdr message{};
  message.msg_name = result.from.storage.data();
  message.msg_namelen = sizeof(result.from.storage);
  message.msg_iov = &io;
  message.msg_iovlen = 1;
  message.msg_control = control;
  message.msg_controllen = sizeof control;
  const ssize_t got = recvmsg(m_fd, &message, MSG_DONTWAIT | MSG_TRUNC);
  if (got < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return result;  // Timeout
    result.status = UdpStatus::Error;
    result.error = errno;
    return result;
  }
  result.status = UdpStatus::Ok;
  result.datagram_size = static_cast<std::size_t>(got);
  result.size = std::min(result.datagram_size, buffer.size());
  result.from.length = message.msg_namelen;
  for (cmsghdr* c = CMSG_FIRSTHDR(&message); c != nullptr; c = CMSG_NXTHDR(&message, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
      timespec stamp{};
      std::memcpy(&stamp, CMSG_DATA(c), sizeof stamp);
      result.kernel_stamp_ns =
          static_cast<std::int64_t>(stamp.tv_sec) * 1'000'000'000 + stamp.tv_nsec;
    }
  }
  return result;
}

bool UdpSocket::sendTo(std::span<const char> data, const UdpPeer& to) {
  if (m_fd < 0 || to.length == 0) return false;
  const ssize_t sent = ::sendto(m_fd, data.data(), data.size(), MSG_DONTWAIT | MSG_NOSIGNAL,
                                reinterpret_cast<const sockaddr*>(to.storage.data()), to.length);
  return sent == static_cast<ssize_t>(data.size());
}

bool UdpSocket::send(std::span<const char> data) {
  if (m_fd < 0) return false;
  const ssize_t sent = ::send(m_fd, data.data(), data.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
  return sent == static_cast<ssize_t>(data.size());
}

}  // namespace hg
