#include "pdo_engine.hpp"

#include "lindelta/canopen/objects.hpp"
#include "lindelta/canopen/pdo.hpp"
#include "lindelta/canopen/sdo_abort.hpp"

namespace lindelta::sim::detail {

using can::Frame;
using canopen::PdoEntry;
namespace ac = canopen::abort_code;
namespace cob = canopen::cob;
namespace od = canopen::od;

namespace {
bool is_comm(std::uint16_t i) noexcept {
  return (i >= od::rpdo_comm && i < od::rpdo_comm + 4) || (i >= od::tpdo_comm && i < od::tpdo_comm + 4);
}
bool is_map(std::uint16_t i) noexcept {
  return (i >= od::rpdo_map && i < od::rpdo_map + 4) || (i >= od::tpdo_map && i < od::tpdo_map + 4);
}
}  // namespace

std::uint32_t PdoEngine::check_mapping(std::uint16_t map_index, std::uint8_t count) const noexcept {
  if (count > 8) return ac::bad_value;
  const bool rx = map_index < od::tpdo_map;
  int bits = 0;
  for (std::uint8_t s = 1; s <= count; ++s) {
    const PdoEntry pe = PdoEntry::decode(od_.u32(map_index, s));
    const Entry* e = od_.find(pe.index, pe.sub);
    if (!e || !e->mappable || e->size * 8 != pe.bits) return ac::not_mappable;
    if (rx && e->access != Access::Rw) return ac::not_mappable;
    bits += pe.bits;
  }
  return bits > 64 ? ac::pdo_too_long : 0;
}

std::uint32_t PdoEngine::write(Entry& e, std::uint32_t v, bool mapping_read_only, bool& stored) noexcept {
  stored = false;
  if (is_comm(e.index) && e.sub == 1) {
    // A valid COB-ID cannot change to another valid one (CiA 301 §7.5.2.35).
    const std::uint32_t old = e.u32();
    if (!(old & cob::invalid) && !(v & cob::invalid) && (old & 0x7FF) != (v & 0x7FF)) return ac::bad_value;
  }
  // Transmission types: 241-251 are reserved, 252-253 (RTR only) not supported.
  if (is_comm(e.index) && e.sub == 2 && v > 240 && v < 254) return ac::bad_value;
  if (!is_map(e.index)) return 0;
  if (mapping_read_only) return ac::read_only;
  // Mapping changes only while the PDO is invalid, entries only with the count at zero.
  if (!(od_.u32(static_cast<std::uint16_t>(e.index - 0x200), 1) & cob::invalid)) return ac::unsupported_access;
  if (e.sub != 0) return od_.u32(e.index, 0) != 0 ? ac::unsupported_access : 0;
  const std::uint32_t old = e.u32();
  e.set(v);  // validate with the new count in place
  const std::uint32_t r = v ? check_mapping(e.index, static_cast<std::uint8_t>(v)) : 0;
  if (r) e.set(old);
  stored = r == 0;
  return r;
}

int PdoEngine::rpdo_of(std::uint32_t cob_id) const noexcept {
  for (int k = 0; k < 4; ++k) {
    const std::uint32_t id = od_.u32(static_cast<std::uint16_t>(od::rpdo_comm + k), 1);
    if (!(id & cob::invalid) && (id & 0x7FF) == cob_id) return k;
  }
  return -1;
}

bool PdoEngine::receive(int k, const Frame& f, PdoSink& sink) noexcept {
  const auto map = static_cast<std::uint16_t>(od::rpdo_map + k);
  int bytes = 0;
  const std::uint32_t count = od_.u32(map, 0);
  for (std::uint8_t s = 1; s <= count; ++s) bytes += PdoEntry::decode(od_.u32(map, s)).bits / 8;
  if (f.len < bytes) return false;
  rx_[k].fresh = true;
  rx_[k].data = f.data;
  if (od_.u32(static_cast<std::uint16_t>(od::rpdo_comm + k), 2) > 240) apply(k, sink);  // asynchronous
  return true;
}

void PdoEngine::apply(int k, PdoSink& sink) noexcept {
  const auto map = static_cast<std::uint16_t>(od::rpdo_map + k);
  const std::uint32_t count = od_.u32(map, 0);
  int off = 0;
  for (std::uint8_t s = 1; s <= count; ++s) {
    const PdoEntry pe = PdoEntry::decode(od_.u32(map, s));
    Entry* e = od_.find(pe.index, pe.sub);
    const int nb = pe.bits / 8;
    if (e && off + nb <= 8) sink.rpdo_value(*e, &rx_[k].data[off], nb);
    off += nb;
  }
  rx_[k].fresh = false;
}

bool PdoEngine::latch(PdoSink& sink) noexcept {
  bool any = false;
  for (int k = 0; k < 4; ++k) {
    const auto comm = static_cast<std::uint16_t>(od::rpdo_comm + k);
    const bool valid = !(od_.u32(comm, 1) & cob::invalid);
    if (valid && rx_[k].fresh && od_.u32(comm, 2) <= 240) {
      apply(k, sink);
      any = true;
    }
  }
  return any;
}

Frame PdoEngine::pack_tpdo(int k, std::uint32_t cob_id) const noexcept {
  const auto map = static_cast<std::uint16_t>(od::tpdo_map + k);
  const std::uint32_t count = od_.u32(map, 0);
  Frame f = can::make_frame(cob_id & 0x7FF, 0);
  int off = 0;
  for (std::uint8_t s = 1; s <= count; ++s) {
    const PdoEntry pe = PdoEntry::decode(od_.u32(map, s));
    const Entry* e = od_.find(pe.index, pe.sub);
    const int nb = pe.bits / 8;
    if (e && off + nb <= 8) canopen::put_le(&f.data[off], e->u32(), nb);
    off += nb;
  }
  f.len = static_cast<std::uint8_t>(off < 8 ? off : 8);
  return f;
}

std::size_t PdoEngine::due_tpdos(std::array<Frame, 4>& out) noexcept {
  std::size_t n = 0;
  for (int k = 0; k < 4; ++k) {
    const auto comm = static_cast<std::uint16_t>(od::tpdo_comm + k);
    const std::uint32_t id = od_.u32(comm, 1), type = od_.u32(comm, 2);
    if ((id & cob::invalid) || type == 0 || type > 240) continue;
    if (++tx_count_[k] < type) continue;
    tx_count_[k] = 0;
    out[n++] = pack_tpdo(k, id);
  }
  return n;
}

std::size_t PdoEngine::event_tpdos(can::Nanos now, std::array<Frame, 4>& out) noexcept {
  std::size_t n = 0;
  for (int k = 0; k < 4; ++k) {
    const auto comm = static_cast<std::uint16_t>(od::tpdo_comm + k);
    const std::uint32_t id = od_.u32(comm, 1), type = od_.u32(comm, 2);
    if ((id & cob::invalid) || type < 254) continue;
    Event& ev = event_[static_cast<std::size_t>(k)];
    const Frame f = pack_tpdo(k, id);
    const can::Nanos since = now - ev.at;
    const can::Nanos inhibit{static_cast<long long>(od_.u32(comm, 3)) * 100'000};
    const std::uint32_t timer_ms = od_.u32(comm, 5);
    const bool changed = !ev.sent || f.len != ev.last.len || f.data != ev.last.data;
    const bool timer = timer_ms && since >= std::chrono::milliseconds(timer_ms);
    if (!((changed && (!ev.sent || since >= inhibit)) || timer)) continue;
    ev = {true, f, now};
    out[n++] = f;
  }
  return n;
}

void PdoEngine::reset() noexcept {
  rx_ = {};
  tx_count_ = {};
  event_ = {};
}

}  // namespace lindelta::sim::detail
