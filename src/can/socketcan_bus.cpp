#include "lindelta/can/socketcan_bus.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <stdexcept>

namespace lindelta::can {
namespace {

[[noreturn]] void fail(const std::string& iface, const char* what, int err) {
  throw std::runtime_error("SocketCAN " + iface + ": " + what + ": " + std::strerror(err));
}

}  // namespace

SocketCanBus::SocketCanBus(const std::string& interface, const std::vector<Filter>& filters,
                           bool receive_own) {
  if (interface.empty() || interface.size() >= IFNAMSIZ)
    throw std::invalid_argument("SocketCAN: bad interface name '" + interface + "'");
  std::memcpy(name_, interface.c_str(), interface.size() + 1);
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) fail(interface, "socket(PF_CAN, SOCK_RAW, CAN_RAW) failed (no CAN support in this kernel?)", errno);
  try {
    ifreq ifr{};
    std::memcpy(ifr.ifr_name, interface.c_str(), interface.size() + 1);
    if (::ioctl(fd_, SIOCGIFINDEX, &ifr) < 0) fail(interface, "no such interface", errno);
    can_err_mask_t err_mask = CAN_ERR_MASK;
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) < 0)
      fail(interface, "enabling error frames", errno);
    if (!filters.empty()) {
      std::vector<can_filter> k(filters.size());
      for (std::size_t i = 0; i < filters.size(); ++i) k[i] = {filters[i].id, filters[i].mask};
      if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, k.data(), socklen_t(k.size() * sizeof(can_filter))) < 0)
        fail(interface, "setting receive filters", errno);
    }
    int own = receive_own ? 1 : 0;
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof own) < 0)
      fail(interface, "CAN_RAW_RECV_OWN_MSGS", errno);
    int on = 1;
    if (::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) < 0)
      fail(interface, "enabling receive timestamps", errno);
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifr.ifr_ifindex;
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) fail(interface, "bind", errno);
  } catch (...) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
}

SocketCanBus::~SocketCanBus() {
  if (fd_ >= 0) ::close(fd_);
}

SendStatus SocketCanBus::send(const Frame& f) noexcept {
  if (f.error || f.len > 8) return SendStatus::Error;
  can_frame k{};
  k.can_id = f.extended ? ((f.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (f.id & CAN_SFF_MASK);
  if (f.rtr) k.can_id |= CAN_RTR_FLAG;
  k.can_dlc = f.len;
  std::memcpy(k.data, f.data.data(), 8);
  const ssize_t n = ::send(fd_, &k, sizeof k, MSG_DONTWAIT);
  if (n == static_cast<ssize_t>(sizeof k)) return SendStatus::Ok;
  last_errno_ = n < 0 ? errno : EIO;
  if (last_errno_ == ENOBUFS || last_errno_ == EAGAIN) return SendStatus::BufferFull;
  return SendStatus::Error;
}

RecvStatus SocketCanBus::receive(Frame& out, Nanos timeout) noexcept {
  if (timeout.count() > 0) {  // a poll (timeout 0) goes straight to the non-blocking read
    pollfd p{fd_, POLLIN, 0};
    const long long ns = timeout.count();
    const timespec ts{static_cast<time_t>(ns / 1'000'000'000LL), static_cast<long>(ns % 1'000'000'000LL)};
    const int r = ::ppoll(&p, 1, &ts, nullptr);
    if (r == 0) return RecvStatus::Timeout;
    if (r < 0) {
      last_errno_ = errno;
      return errno == EINTR ? RecvStatus::Timeout : RecvStatus::Error;
    }
  }
  can_frame k{};
  iovec iov{&k, sizeof k};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
  if (n < 0) {
    last_errno_ = errno;
    return (errno == EAGAIN || errno == EINTR) ? RecvStatus::Timeout : RecvStatus::Error;
  }
  if (n != static_cast<ssize_t>(sizeof k)) return RecvStatus::Timeout;  // CAN FD or short: ignored
  out = Frame{};
  out.error = k.can_id & CAN_ERR_FLAG;
  out.extended = k.can_id & CAN_EFF_FLAG;
  out.rtr = k.can_id & CAN_RTR_FLAG;
  out.id = out.error ? (k.can_id & CAN_ERR_MASK) : out.extended ? (k.can_id & CAN_EFF_MASK) : (k.can_id & CAN_SFF_MASK);
  out.len = k.can_dlc > 8 ? 8 : k.can_dlc;
  std::memcpy(out.data.data(), k.data, 8);
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMPNS) {
      timespec ts;
      std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
      out.timestamp = Nanos{static_cast<long long>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec};
    }
  }
  return RecvStatus::Ok;
}

Nanos SocketCanBus::now() const noexcept {
  timespec ts;
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return Nanos{static_cast<long long>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec};
}

}  // namespace lindelta::can
