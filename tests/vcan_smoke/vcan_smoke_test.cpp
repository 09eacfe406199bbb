// Smoke test of the kernel CAN bus the `vcan` tests run on (label vcan):
// raw CAN sockets on vcan0 through the plain Linux API, independent of
// lindelta's own CAN layer, so a failure here points at the environment
// (tools/vcan/run-tests.sh) and not at lindelta. It fails when vcan0 is
// missing: the harness only runs it where vcan0 exists.
// Receive waits are long (TCG guests are slow) and no assertion depends on
// how fast anything runs, only on what arrives.
#include <gtest/gtest.h>

// glibc's net/if.h before the kernel headers: the other order redefines struct ifreq.
#include <net/if.h>
#include <net/if_arp.h>

#include <linux/can.h>
#include <linux/can/raw.h>
#include <linux/sockios.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>

namespace {

constexpr const char* kIface = "vcan0";
constexpr int kWaitMs = 10000;  // generous: only reached when a frame is missing

std::string errno_text(const char* what) {
  return std::string(what) + ": " + std::strerror(errno);
}

struct Received {
  can_frame frame{};
  int msg_flags = 0;
  std::optional<timeval> stamp;  // SCM_TIMESTAMP, when SO_TIMESTAMP is on
};

// One raw CAN socket bound to vcan0.
class RawSocket {
 public:
  RawSocket() = default;
  RawSocket(const RawSocket&) = delete;
  RawSocket& operator=(const RawSocket&) = delete;
  ~RawSocket() {
    if (fd_ >= 0) ::close(fd_);
  }

  // Empty string on success, else what failed.
  std::string open() {
    fd_ = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (fd_ < 0) return errno_text("socket(PF_CAN, SOCK_RAW, CAN_RAW) (no CAN in this kernel?)");
    const unsigned index = ::if_nametoindex(kIface);
    if (index == 0) return errno_text("if_nametoindex(vcan0) (vcan0 does not exist)");
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(index);
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) return errno_text("bind to vcan0");
    return {};
  }

  int fd() const { return fd_; }

  std::string set_int(int level, int name, int value, const char* what) {
    if (::setsockopt(fd_, level, name, &value, sizeof value) != 0) return errno_text(what);
    return {};
  }

  std::string send(const can_frame& f) {
    // vcan delivers synchronously; ENOBUFS would only mean a full queue, so retry briefly.
    for (int attempt = 0; attempt < 1000; ++attempt) {
      const ssize_t n = ::write(fd_, &f, sizeof f);
      if (n == static_cast<ssize_t>(sizeof f)) return {};
      if (n < 0 && errno == ENOBUFS) {
        ::usleep(1000);
        continue;
      }
      if (n < 0) return errno_text("write(can_frame)");
      return "short write of a can_frame: " + std::to_string(n) + " bytes";
    }
    return "write(can_frame): ENOBUFS for 1000 attempts";
  }

  // True if a frame is waiting, after at most timeout_ms.
  bool readable(int timeout_ms) const {
    pollfd p{fd_, POLLIN, 0};
    return ::poll(&p, 1, timeout_ms) == 1 && (p.revents & POLLIN) != 0;
  }

  // One frame with its flags and kernel timestamp; nullopt + err on failure.
  std::optional<Received> receive(std::string& err, int timeout_ms = kWaitMs) {
    if (!readable(timeout_ms)) {
      err = "no frame arrived within " + std::to_string(timeout_ms) + " ms";
      return std::nullopt;
    }
    Received r;
    iovec iov{&r.frame, sizeof r.frame};
    alignas(cmsghdr) std::array<char, CMSG_SPACE(sizeof(timeval)) * 2> control{};
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control.data();
    msg.msg_controllen = control.size();
    const ssize_t n = ::recvmsg(fd_, &msg, 0);
    if (n < 0) {
      err = errno_text("recvmsg");
      return std::nullopt;
    }
    if (n != static_cast<ssize_t>(sizeof(can_frame))) {
      err = "recvmsg gave " + std::to_string(n) + " bytes, not one can_frame";
      return std::nullopt;
    }
    r.msg_flags = msg.msg_flags;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMP) {
        timeval tv{};
        std::memcpy(&tv, CMSG_DATA(c), sizeof tv);
        r.stamp = tv;
      }
    }
    return r;
  }

 private:
  int fd_ = -1;
};

can_frame make_frame(canid_t id, std::uint8_t len, std::uint8_t seed) {
  can_frame f{};
  f.can_id = id;
  f.len = len;
  for (std::uint8_t i = 0; i < len && (id & CAN_RTR_FLAG) == 0; ++i) {
    f.data[i] = static_cast<std::uint8_t>(seed * 31u + i * 7u + 1u);
  }
  return f;
}

// Same identifier (with EFF/RTR flags), length and, for data frames, bytes.
::testing::AssertionResult same_frame(const can_frame& want, const can_frame& got) {
  if (want.can_id != got.can_id)
    return ::testing::AssertionFailure() << "can_id 0x" << std::hex << got.can_id << ", want 0x" << want.can_id;
  if (want.len != got.len)
    return ::testing::AssertionFailure() << "len " << int(got.len) << ", want " << int(want.len)
                                         << " (id 0x" << std::hex << want.can_id << ")";
  if ((want.can_id & CAN_RTR_FLAG) == 0 && std::memcmp(want.data, got.data, want.len) != 0)
    return ::testing::AssertionFailure() << "data differs (id 0x" << std::hex << want.can_id << ")";
  return ::testing::AssertionSuccess();
}

double seconds(const timeval& tv) { return double(tv.tv_sec) + double(tv.tv_usec) * 1e-6; }

double now_seconds() {
  timeval tv{};
  ::gettimeofday(&tv, nullptr);
  return seconds(tv);
}

class Vcan0 : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string e1 = tx.open();
    ASSERT_TRUE(e1.empty()) << e1 << " -- run the vcan tests with tools/vcan/run-tests.sh BUILD_DIR";
    const std::string e2 = rx.open();
    ASSERT_TRUE(e2.empty()) << e2;
  }
  RawSocket tx;
  RawSocket rx;
};

TEST(Vcan0Interface, ExistsIsUpAndIsACanDevice) {
  const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  ASSERT_GE(fd, 0) << errno_text("socket(PF_CAN, SOCK_RAW, CAN_RAW)")
                   << " -- this kernel has no CAN: use tools/vcan/run-tests.sh";
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, kIface, IFNAMSIZ - 1);
  const int flags_rc = ::ioctl(fd, SIOCGIFFLAGS, &ifr);
  const std::string flags_err = flags_rc == 0 ? "" : errno_text("SIOCGIFFLAGS vcan0");
  const short flags = ifr.ifr_flags;
  const int hw_rc = ::ioctl(fd, SIOCGIFHWADDR, &ifr);
  const int family = ifr.ifr_hwaddr.sa_family;
  ::close(fd);
  ASSERT_EQ(flags_rc, 0) << flags_err << " (vcan0 does not exist)";
  EXPECT_NE(flags & IFF_UP, 0) << "vcan0 exists but is down (ip link set up vcan0)";
  ASSERT_EQ(hw_rc, 0);
  EXPECT_EQ(family, ARPHRD_CAN) << "vcan0 is not a CAN device";
}

TEST_F(Vcan0, FramesOfEveryKindArriveIntactAndInOrder) {
  const std::array<can_frame, 6> kinds = {
      make_frame(0x123, 8, 1),                                 // standard, full
      make_frame(0x7FF, 0, 2),                                 // highest standard id, empty
      make_frame(0x000, 1, 3),                                 // id 0 (NMT's), one byte
      make_frame(0x1ABCDEF5u | CAN_EFF_FLAG, 5, 4),            // extended
      make_frame(0x456u | CAN_RTR_FLAG, 4, 5),                 // remote request
      make_frame(0x1FFFFFFFu | CAN_EFF_FLAG | CAN_RTR_FLAG, 0, 6),  // extended remote
  };
  for (const can_frame& f : kinds) ASSERT_EQ(tx.send(f), "");
  // A burst, read only after all of it is queued: order and content must hold.
  constexpr int kBurst = 64;
  for (int i = 0; i < kBurst; ++i) {
    ASSERT_EQ(tx.send(make_frame(0x180u + i, static_cast<std::uint8_t>(i % 9), static_cast<std::uint8_t>(i))), "");
  }
  std::string err;
  for (const can_frame& f : kinds) {
    const auto r = rx.receive(err);
    ASSERT_TRUE(r) << err;
    EXPECT_TRUE(same_frame(f, r->frame));
  }
  for (int i = 0; i < kBurst; ++i) {
    const auto r = rx.receive(err);
    ASSERT_TRUE(r) << "burst frame " << i << ": " << err;
    EXPECT_TRUE(same_frame(make_frame(0x180u + i, static_cast<std::uint8_t>(i % 9), static_cast<std::uint8_t>(i)),
                           r->frame))
        << "burst frame " << i;
  }
  // vcan loops back during write(): everything sent has been delivered by now.
  EXPECT_FALSE(rx.readable(0)) << "more frames than were sent";
  EXPECT_FALSE(tx.readable(0)) << "the sender got its own frames without CAN_RAW_RECV_OWN_MSGS";
}

TEST_F(Vcan0, KernelReceiveTimestampsArePresentAndPlausible) {
  ASSERT_EQ(rx.set_int(SOL_SOCKET, SO_TIMESTAMP, 1, "setsockopt SO_TIMESTAMP"), "");
  // SIOCGSTAMP only answers on a socket without SO_TIMESTAMP (the kernel then
  // keeps the stamp on the socket instead of in a cmsg): a third socket.
  RawSocket plain;
  const std::string e = plain.open();
  ASSERT_TRUE(e.empty()) << e;
  // Only bounds the clock itself gives: stamped after we sent, before we looked.
  constexpr double kClockSlack = 1.0;
  double previous = 0.0;
  double previous_ioctl = 0.0;
  std::string err;
  for (int i = 0; i < 8; ++i) {
    const double before = now_seconds();
    ASSERT_EQ(tx.send(make_frame(0x300u + i, 8, static_cast<std::uint8_t>(i))), "");
    const auto r = rx.receive(err);
    const auto p = plain.receive(err);
    const double after = now_seconds();
    ASSERT_TRUE(r) << err;
    ASSERT_TRUE(p) << err;
    ASSERT_TRUE(r->stamp.has_value()) << "frame " << i << " came without an SCM_TIMESTAMP";
    EXPECT_FALSE(p->stamp.has_value()) << "SCM_TIMESTAMP on a socket that did not ask for it";
    const double t = seconds(*r->stamp);
    EXPECT_GT(t, 0.0);
    EXPECT_GE(t, before - kClockSlack) << "frame " << i;
    EXPECT_LE(t, after + kClockSlack) << "frame " << i;
    EXPECT_GE(t, previous) << "timestamps went backwards at frame " << i;
    previous = t;
    // Not compared with the cmsg stamp: until the kernel's deferred switch-on
    // of receive stamping lands, each socket stamps its copy when read.
    timeval ioctl_tv{};
    ASSERT_EQ(::ioctl(plain.fd(), SIOCGSTAMP, &ioctl_tv), 0) << errno_text("SIOCGSTAMP");
    const double t_ioctl = seconds(ioctl_tv);
    EXPECT_GE(t_ioctl, before - kClockSlack) << "SIOCGSTAMP, frame " << i;
    EXPECT_LE(t_ioctl, after + kClockSlack) << "SIOCGSTAMP, frame " << i;
    EXPECT_GE(t_ioctl, previous_ioctl) << "SIOCGSTAMP went backwards at frame " << i;
    previous_ioctl = t_ioctl;
  }
}

TEST_F(Vcan0, RecvOwnMsgsEchoesToTheSenderWithConfirm) {
  ASSERT_EQ(tx.set_int(SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, 1, "setsockopt CAN_RAW_RECV_OWN_MSGS"), "");
  const can_frame f = make_frame(0x601, 8, 9);
  ASSERT_EQ(tx.send(f), "");
  std::string err;
  const auto own = tx.receive(err);
  ASSERT_TRUE(own) << "own frame: " << err;
  EXPECT_TRUE(same_frame(f, own->frame));
  EXPECT_NE(own->msg_flags & MSG_CONFIRM, 0) << "the echo to the sender lacks MSG_CONFIRM";
  const auto other = rx.receive(err);
  ASSERT_TRUE(other) << "other socket: " << err;
  EXPECT_TRUE(same_frame(f, other->frame));
  EXPECT_EQ(other->msg_flags & MSG_CONFIRM, 0) << "another socket's copy must not carry MSG_CONFIRM";
  EXPECT_NE(other->msg_flags & MSG_DONTROUTE, 0) << "a locally sent frame lacks MSG_DONTROUTE";
}

TEST_F(Vcan0, ReceiveFilterPassesOnlyTheMatchingIdentifier) {
  // Standard data frame 0x181 only: the mask includes the EFF and RTR flags.
  const can_filter filter{0x181, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG};
  ASSERT_EQ(::setsockopt(rx.fd(), SOL_CAN_RAW, CAN_RAW_FILTER, &filter, sizeof filter), 0)
      << errno_text("setsockopt CAN_RAW_FILTER");
  const can_frame wanted = make_frame(0x181, 6, 7);
  for (const can_frame& f : {make_frame(0x180, 8, 1), make_frame(0x182, 8, 2),
                             make_frame(0x181u | CAN_EFF_FLAG, 8, 3), make_frame(0x181u | CAN_RTR_FLAG, 6, 4),
                             wanted}) {
    ASSERT_EQ(tx.send(f), "");
  }
  std::string err;
  const auto r = rx.receive(err);
  ASSERT_TRUE(r) << err;
  EXPECT_TRUE(same_frame(wanted, r->frame)) << "the first frame through the filter is not the wanted one";
  EXPECT_FALSE(rx.readable(0)) << "a frame the filter should have dropped got through";
}

}  // namespace
