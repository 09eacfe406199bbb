#include "lindelta/can/bus_log.hpp"

#include <cinttypes>
#include <cstdlib>
#include <cstring>
#include <ctime>

namespace lindelta::can {

std::size_t format_candump(const Frame& f, Nanos time, const char* iface, char* buf,
                           std::size_t size) noexcept {
  const long long ns = time.count() < 0 ? 0 : time.count();
  const long long sec = ns / 1'000'000'000LL;
  const long long us = (ns % 1'000'000'000LL) / 1000;
  // Error frames are logged with CAN_ERR_FLAG (0x20000000) set and an 8-digit id, as candump does.
  int n;
  if (f.error)
    n = std::snprintf(buf, size, "(%lld.%06lld) %s %08" PRIX32 "#", sec, us, iface, f.id | 0x20000000u);
  else if (f.extended)
    n = std::snprintf(buf, size, "(%lld.%06lld) %s %08" PRIX32 "#", sec, us, iface, f.id & 0x1FFFFFFFu);
  else
    n = std::snprintf(buf, size, "(%lld.%06lld) %s %03" PRIX32 "#", sec, us, iface, f.id & 0x7FFu);
  if (n < 0 || static_cast<std::size_t>(n) >= size) return 0;
  std::size_t pos = static_cast<std::size_t>(n);
  static constexpr char hex[] = "0123456789ABCDEF";
  if (f.rtr) {
    if (pos + 3 > size) return 0;
    buf[pos++] = 'R';
  } else {
    const int len = f.len > 8 ? 8 : f.len;
    if (pos + 2 * len + 2 > size) return 0;
    for (int i = 0; i < len; ++i) {
      buf[pos++] = hex[f.data[i] >> 4];
      buf[pos++] = hex[f.data[i] & 0xF];
    }
  }
  buf[pos++] = '\n';
  buf[pos] = '\0';
  return pos;
}

namespace {
int hexval(char c) noexcept {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}
}  // namespace

bool parse_candump(const char* line, Frame& f) noexcept {
  f = Frame{};
  const char* p = line;
  if (*p++ != '(') return false;
  long long sec = 0, us = 0;
  int digits = 0;
  while (*p >= '0' && *p <= '9') { sec = sec * 10 + (*p++ - '0'); if (++digits > 12) return false; }
  if (digits == 0 || *p++ != '.') return false;
  digits = 0;
  while (*p >= '0' && *p <= '9') { if (digits < 6) us = us * 10 + (*p - '0'); ++p; ++digits; }
  if (digits == 0) return false;
  for (; digits < 6; ++digits) us *= 10;
  if (*p++ != ')' || *p++ != ' ') return false;
  while (*p && *p != ' ') ++p;  // interface
  if (*p++ != ' ') return false;
  std::uint32_t id = 0;
  int idlen = 0;
  for (int v; (v = hexval(*p)) >= 0; ++p) { id = id << 4 | static_cast<std::uint32_t>(v); if (++idlen > 8) return false; }
  if (*p++ != '#' || (idlen != 3 && idlen != 8)) return false;
  if (idlen == 8) {
    if (id & 0x20000000u) { f.error = true; id &= 0x1FFFFFFFu; }
    else f.extended = true;
  } else if (id > 0x7FF) {
    return false;
  }
  f.id = id;
  if (*p == 'R') { f.rtr = true; ++p; }
  else {
    int len = 0;
    while (hexval(p[0]) >= 0 && hexval(p[1]) >= 0) {
      if (len == 8) return false;
      f.data[len++] = static_cast<std::uint8_t>(hexval(p[0]) << 4 | hexval(p[1]));
      p += 2;
    }
    f.len = static_cast<std::uint8_t>(len);
  }
  if (*p != '\0' && *p != '\n' && *p != ' ' && *p != '\r') return false;
  f.timestamp = Nanos{sec * 1'000'000'000LL + us * 1000};
  return true;
}

LoggedBus::LoggedBus(Bus& inner, std::size_t capacity, bool wall_clock, const char* iface)
    : inner_(inner), wall_clock_(wall_clock), iface_(iface ? iface : inner.name()) {
  std::size_t cap = 1;
  while (cap < capacity) cap <<= 1;
  ring_.resize(cap);
  mask_ = cap - 1;
}

void LoggedBus::record(const Frame& f) noexcept {
  if (!enabled_.load(std::memory_order_relaxed)) return;
  const std::size_t h = head_.load(std::memory_order_relaxed);
  if (h - tail_.load(std::memory_order_acquire) > mask_) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  Nanos t = inner_.now();
  if (wall_clock_) {
    if (f.timestamp.count()) {
      t = f.timestamp;
    } else {
      timespec ts;
      ::clock_gettime(CLOCK_REALTIME, &ts);
      t = Nanos{static_cast<long long>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec};
    }
  }
  ring_[h & mask_] = Entry{f, t};
  head_.store(h + 1, std::memory_order_release);
}

SendStatus LoggedBus::send(const Frame& f) noexcept {
  const SendStatus s = inner_.send(f);
  if (s == SendStatus::Ok) {
    Frame g = f;
    g.timestamp = Nanos{0};
    record(g);
  }
  return s;
}

RecvStatus LoggedBus::receive(Frame& out, Nanos timeout) noexcept {
  const RecvStatus s = inner_.receive(out, timeout);
  if (s == RecvStatus::Ok) record(out);
  return s;
}

std::size_t LoggedBus::flush(std::FILE* out, bool sync) noexcept {
  std::size_t t = tail_.load(std::memory_order_relaxed);
  const std::size_t h = head_.load(std::memory_order_acquire);
  std::size_t n = 0;
  char line[128];
  for (; t != h; ++t, ++n) {
    const Entry& e = ring_[t & mask_];
    const std::size_t len = format_candump(e.f, e.t, iface_.c_str(), line, sizeof line);
    if (len && out) std::fwrite(line, 1, len, out);
  }
  tail_.store(t, std::memory_order_release);
  if (out && sync) std::fflush(out);
  return n;
}

}  // namespace lindelta::can
