#include "lindelta/sim/drive.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "lindelta/canopen/emcy.hpp"
#include "lindelta/canopen/pdo.hpp"
#include "lindelta/canopen/sdo_abort.hpp"
#include "lindelta/canopen/units.hpp"

namespace lindelta::sim {

using namespace lindelta::canopen;
using can::Frame;
using can::Nanos;
namespace ac = canopen::abort_code;

namespace {

enum Access : std::uint8_t { Ro, Rw, Const };

struct Entry {
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint8_t size = 0;  // bytes; 0 = variable length (string, domain) up to 32
  Access access = Rw;
  bool mappable = false;
  bool signed_ = false;
  std::uint8_t len = 0;
  std::array<std::uint8_t, 32> data{};
  std::uint32_t u32() const noexcept { return get_le(data.data(), std::min<int>(len, 4)); }
  std::int32_t s32() const noexcept {
    const std::uint32_t v = u32();
    if (len == 1) return static_cast<std::int8_t>(v);
    if (len == 2) return static_cast<std::int16_t>(v);
    return static_cast<std::int32_t>(v);
  }
  void set(std::uint32_t v) noexcept { put_le(data.data(), v, len); }
};

constexpr std::uint8_t kNmtBooting = 0xFE;  // internal: not yet booted

}  // namespace

struct SimDrive::Impl {
  can::Bus& bus;
  DriveParams prm;
  std::vector<Entry> od, od_defaults;
  // Hot entries (the vector never reallocates after construction).
  Entry *cw = nullptr, *sw = nullptr, *mode_op = nullptr, *mode_disp = nullptr, *pos = nullptr, *vel = nullptr,
        *tq = nullptr, *target_pos = nullptr, *target_tq = nullptr, *tq_off = nullptr, *max_tq = nullptr,
        *err_code = nullptr, *err_reg = nullptr, *hb_time = nullptr, *ip_value = nullptr, *ip_index = nullptr,
        *fe_window = nullptr, *qs_option = nullptr, *hb_consumer = nullptr;

  // NMT
  std::uint8_t nmt = kNmtBooting;
  bool booting = false;
  Nanos boot_at{0};
  Nanos next_hb{0};
  Nanos now{0};
  bool master_hb_seen = false;  // consumer monitoring starts with the first heartbeat
  Nanos master_hb{0};
  // CiA 402
  Cia402State state = Cia402State::NotReadyToSwitchOn;
  std::uint16_t last_cw = 0;
  bool fault_persistent = false;
  // PDO
  struct Rx { bool fresh = false; std::uint8_t len = 0; std::array<std::uint8_t, 8> data{}; };
  std::array<Rx, 4> rx{};
  std::array<std::uint32_t, 4> tx_count{};
  SyncRecord sync_rec;
  std::uint32_t rpdo_count = 0;
  // SDO server
  enum class Sdo : std::uint8_t { Idle, Download, Upload } sdo = Sdo::Idle;
  std::uint16_t sdo_index = 0;
  std::uint8_t sdo_sub = 0;
  bool sdo_toggle = false;
  std::array<std::uint8_t, 32> sdo_buf{};
  std::size_t sdo_len = 0, sdo_pos = 0;
  struct Late { Frame f; Nanos at; };
  std::array<Late, 16> late{};
  std::size_t late_n = 0;
  // Mechanics
  double angle = 0, vel_rad = 0, meas_torque = 0, applied = 0;
  double prev_target = 0, cur_target = 0, t_sync = 0;  // [counts], [s]
  // Injection
  bool hb_on = true, boots = true, silent = false, mode_stuck = false, map_ro = false, short_tpdo = false;
  std::uint32_t refused_modes = 0;
  Nanos sdo_delay{0};
  std::uint16_t abort_index = 0;
  std::uint8_t abort_sub = 0;
  std::uint32_t abort_value = 0;
  bool abort_writes_only = false;
  std::uint16_t force_set = 0, force_clear = 0;
  std::uint32_t emcy_count = 0;

  Impl(can::Bus& b, const DriveParams& p) : bus(b), prm(p) { build(); }

  void add(std::uint16_t index, std::uint8_t sub, std::uint8_t size, Access a, std::uint32_t v, bool map = false,
           bool sgn = false) {
    Entry e;
    e.index = index;
    e.sub = sub;
    e.size = size;
    e.access = a;
    e.mappable = map;
    e.signed_ = sgn;
    e.len = size;
    e.set(v);
    od.push_back(e);
  }
  void add_string(std::uint16_t index, std::uint8_t sub, Access a, const char* s) {
    Entry e;
    e.index = index;
    e.sub = sub;
    e.size = 0;
    e.access = a;
    e.len = static_cast<std::uint8_t>(std::min<std::size_t>(std::strlen(s), 32));
    std::memcpy(e.data.data(), s, e.len);
    od.push_back(e);
  }

  void build() {
    const std::uint8_t n = prm.node;
    add(od::device_type, 0, 4, Const, 0x00020000u | device_profile_402);
    add(od::error_register, 0, 1, Ro, 0);
    add(od::cycle_period, 0, 4, Rw, 0);
    add_string(od::device_name, 0, Const, "lindelta simulated CiA 402 drive");
    add(od::consumer_heartbeat, 0, 1, Const, 1);
    add(od::consumer_heartbeat, 1, 4, Rw, 0);  // node << 16 | time [ms]
    add(od::producer_heartbeat, 0, 2, Rw, 0);
    add(od::identity, 0, 1, Const, 4);
    add(od::identity, 1, 4, Const, 0x004C4454);  // vendor id ("LDT")
    add(od::identity, 2, 4, Const, 0x402);
    add(od::identity, 3, 4, Const, 1);
    add(od::identity, 4, 4, Const, n);
    // PDO defaults like a typical drive: RPDO1 controlword, RPDO2 controlword + mode,
    // TPDO1 statusword, TPDO2 statusword + mode display; PDO 3 and 4 invalid and empty.
    for (std::uint16_t k = 0; k < 4; ++k) {
      const std::uint32_t valid = k < 2 ? 0 : cob::invalid;
      add(static_cast<std::uint16_t>(od::rpdo_comm + k), 0, 1, Const, 2);
      add(static_cast<std::uint16_t>(od::rpdo_comm + k), 1, 4, Rw, valid | (cob::rpdo1 + 0x100u * k + n));
      add(static_cast<std::uint16_t>(od::rpdo_comm + k), 2, 1, Rw, 255);
      add(static_cast<std::uint16_t>(od::tpdo_comm + k), 0, 1, Const, 5);
      add(static_cast<std::uint16_t>(od::tpdo_comm + k), 1, 4, Rw, valid | (cob::tpdo1 + 0x100u * k + n));
      add(static_cast<std::uint16_t>(od::tpdo_comm + k), 2, 1, Rw, 255);
      add(static_cast<std::uint16_t>(od::tpdo_comm + k), 3, 2, Rw, 0);
      add(static_cast<std::uint16_t>(od::tpdo_comm + k), 5, 2, Rw, 0);
      PdoMapping rm, tm;
      if (k == 0) { rm.entry[0] = {od::controlword, 0, 16}; rm.count = 1; tm.entry[0] = {od::statusword, 0, 16}; tm.count = 1; }
      if (k == 0 && (prm.fixed_mapping == mode_csp || prm.fixed_mapping == mode_cst)) {
        rm = default_rpdo(prm.fixed_mapping == mode_csp ? DriveMode::Csp : DriveMode::Cst);
        tm = default_tpdo();
      }
      if (k == 1) {
        rm.entry[0] = {od::controlword, 0, 16}; rm.entry[1] = {od::modes_of_operation, 0, 8}; rm.count = 2;
        tm.entry[0] = {od::statusword, 0, 16}; tm.entry[1] = {od::modes_display, 0, 8}; tm.count = 2;
      }
      for (int rx_ = 0; rx_ < 2; ++rx_) {
        const PdoMapping& m = rx_ ? rm : tm;
        const auto idx = static_cast<std::uint16_t>((rx_ ? od::rpdo_map : od::tpdo_map) + k);
        add(idx, 0, 1, Rw, m.count);
        for (std::uint8_t s = 1; s <= 8; ++s) add(idx, s, 4, Rw, s <= m.count ? m.entry[s - 1].encoded() : 0);
      }
    }
    add(0x2000, 0, 0, Rw, 0);  // a domain for segmented transfers ("user data")
    od.back().len = 0;
    add(od::error_code, 0, 2, Ro, 0, true);
    add(od::controlword, 0, 2, Rw, 0, true);
    add(od::statusword, 0, 2, Ro, 0, true);
    add(od::quick_stop_option, 0, 2, Rw, static_cast<std::uint16_t>(prm.quick_stop_option), false, true);
    add(od::modes_of_operation, 0, 1, Rw, 0, true, true);
    add(od::modes_display, 0, 1, Ro, 0, true, true);
    add(od::position_actual, 0, 4, Ro, 0, true, true);
    add(od::following_error_window, 0, 4, Rw, prm.following_error_window);
    add(od::velocity_actual, 0, 4, Ro, 0, true, true);
    add(od::target_torque, 0, 2, Rw, 0, true, true);
    add(od::max_torque, 0, 2, Rw, static_cast<std::uint32_t>(std::lround(prm.max_torque / prm.rated_torque * 1000)), true);
    add(od::rated_torque, 0, 4, Const, static_cast<std::uint32_t>(std::lround(prm.rated_torque * 1000)));
    add(od::torque_actual, 0, 2, Ro, 0, true, true);
    add(od::target_position, 0, 4, Rw, 0, true, true);
    add(od::torque_offset, 0, 2, Rw, 0, true, true);
    add(od::interpolation_period, 0, 1, Const, 2);
    add(od::interpolation_period, 1, 1, Rw, 1);
    add(od::interpolation_period, 2, 1, Rw, static_cast<std::uint8_t>(-3), false, true);
    add(od::supported_modes, 0, 4, Ro, prm.supported_modes);
    od_defaults = od;
    cw = find(od::controlword, 0); sw = find(od::statusword, 0);
    mode_op = find(od::modes_of_operation, 0); mode_disp = find(od::modes_display, 0);
    pos = find(od::position_actual, 0); vel = find(od::velocity_actual, 0); tq = find(od::torque_actual, 0);
    target_pos = find(od::target_position, 0); target_tq = find(od::target_torque, 0);
    tq_off = find(od::torque_offset, 0); max_tq = find(od::max_torque, 0);
    err_code = find(od::error_code, 0); err_reg = find(od::error_register, 0);
    hb_time = find(od::producer_heartbeat, 0); ip_value = find(od::interpolation_period, 1);
    ip_index = find(od::interpolation_period, 2); fe_window = find(od::following_error_window, 0);
    qs_option = find(od::quick_stop_option, 0);
    hb_consumer = find(od::consumer_heartbeat, 1);
  }

  Entry* find(std::uint16_t index, std::uint8_t sub) noexcept {
    for (auto& e : od)
      if (e.index == index && e.sub == sub) return &e;
    return nullptr;
  }
  bool has_index(std::uint16_t index) const noexcept {
    for (const auto& e : od)
      if (e.index == index) return true;
    return false;
  }

  // ------------------------------------------------------------ helpers
  double rad_per_count() const noexcept { return 2 * std::numbers::pi / prm.counts_per_rev; }
  double period() const noexcept {
    const double v = ip_value->u32();
    const int e = static_cast<std::int8_t>(ip_index->u32());
    const double t = v * std::pow(10.0, e);
    return t > 0 ? t : 1e-3;
  }
  double max_torque_nm() const noexcept { return max_tq->u32() * prm.rated_torque / 1000.0; }
  std::int8_t mode() const noexcept { return static_cast<std::int8_t>(mode_disp->u32()); }

  void send(const Frame& f) noexcept {
    if (!silent) bus.send(f);
  }
  void emcy(std::uint16_t code, std::uint8_t reg) noexcept {
    if (nmt == kNmtBooting || nmt == static_cast<std::uint8_t>(NmtState::Stopped)) return;
    Emcy e;
    e.code = code;
    e.register_ = reg;
    send(encode_emcy(prm.node, e));
    ++emcy_count;
  }

  std::uint16_t statusword() const noexcept {
    std::uint16_t s = 0;
    switch (state) {
      case Cia402State::NotReadyToSwitchOn: s = 0x0000; break;
      case Cia402State::SwitchOnDisabled: s = 0x0060; break;
      case Cia402State::ReadyToSwitchOn: s = 0x0031; break;
      case Cia402State::SwitchedOn: s = 0x0033; break;
      case Cia402State::OperationEnabled: s = 0x0037; break;
      case Cia402State::QuickStopActive: s = 0x0017; break;
      case Cia402State::FaultReactionActive: s = 0x001F; break;
      case Cia402State::Fault: s = 0x0008; break;
      case Cia402State::Unknown: s = 0x0000; break;
    }
    s |= sw::remote;
    if (state == Cia402State::OperationEnabled && (mode() == mode_csp || mode() == mode_cst)) {
      s |= sw::following;
      if (mode() == mode_csp) {
        const double err = std::fabs(cur_target - angle / rad_per_count());
        if (err > fe_window->u32()) s |= sw::following_error;
      }
    }
    return static_cast<std::uint16_t>((s | force_set) & ~force_clear);
  }

  std::int32_t counts() const noexcept { return AxisScaling::saturate(angle / rad_per_count()); }

  void refresh() noexcept {
    sw->set(statusword());
    pos->set(static_cast<std::uint32_t>(counts()));
    vel->set(static_cast<std::uint32_t>(AxisScaling::saturate(vel_rad / rad_per_count())));
    const double pm = std::round(meas_torque / prm.rated_torque * 1000.0);
    tq->set(static_cast<std::uint16_t>(static_cast<std::int16_t>(std::clamp(pm, -32768.0, 32767.0))));
  }

  // ------------------------------------------------------------ CiA 402
  void enter_fault_reaction(std::uint16_t code) noexcept {
    std::uint8_t reg = 0x01;
    switch (code >> 12) {
      case 0x2: reg |= 0x02; break;
      case 0x3: reg |= 0x04; break;
      case 0x4: reg |= 0x08; break;
      case 0x8: reg |= (code >> 8) == 0x81 || (code >> 8) == 0x82 ? 0x10 : 0x00; break;
      default: break;
    }
    err_code->set(code);
    err_reg->set(reg);
    if (state != Cia402State::Fault) state = Cia402State::FaultReactionActive;
    emcy(code, reg);
  }

  void apply_controlword(std::uint16_t c) noexcept {
    const bool edge = (c & cw::fault_reset) && !(last_cw & cw::fault_reset);
    last_cw = c;
    const bool disable_voltage = (c & 0x02) == 0;
    const bool quick_stop = (c & 0x06) == 0x02;
    const bool shutdown = (c & 0x87) == 0x06;
    const bool switch_on = (c & 0x8F) == 0x07;
    const bool enable = (c & 0x8F) == 0x0F;
    using S = Cia402State;
    switch (state) {
      case S::Fault:
        if (edge && !fault_persistent) {
          state = S::SwitchOnDisabled;
          err_code->set(0);
          err_reg->set(0);
          emcy(0x0000, 0);
        }
        break;
      case S::SwitchOnDisabled:
        if (shutdown) state = S::ReadyToSwitchOn;
        break;
      case S::ReadyToSwitchOn:
        if (disable_voltage || quick_stop) state = S::SwitchOnDisabled;
        else if (switch_on || enable) state = S::SwitchedOn;
        break;
      case S::SwitchedOn:
        if (disable_voltage || quick_stop) state = S::SwitchOnDisabled;
        else if (shutdown) state = S::ReadyToSwitchOn;
        else if (enable) {
          state = S::OperationEnabled;
          prev_target = cur_target = static_cast<std::int32_t>(target_pos->u32());
          t_sync = 0;
        }
        break;
      case S::OperationEnabled:
        if (disable_voltage) state = S::SwitchOnDisabled;
        else if (quick_stop) state = S::QuickStopActive;
        else if (shutdown) state = S::ReadyToSwitchOn;
        else if (switch_on) state = S::SwitchedOn;
        break;
      case S::QuickStopActive:
        if (disable_voltage) state = S::SwitchOnDisabled;
        else if (enable && qs_option->s32() >= 5) state = S::OperationEnabled;
        break;
      default:
        break;
    }
  }

  // ------------------------------------------------------------ object dictionary
  std::uint32_t check_mapping(std::uint16_t map_index, std::uint8_t count) noexcept {
    if (count > 8) return ac::bad_value;
    const bool rx = map_index < od::tpdo_map;
    int bits = 0;
    for (std::uint8_t s = 1; s <= count; ++s) {
      const PdoEntry pe = PdoEntry::decode(find(map_index, s)->u32());
      const Entry* e = find(pe.index, pe.sub);
      if (!e || !e->mappable || e->size * 8 != pe.bits) return ac::not_mappable;
      if (rx && e->access != Rw) return ac::not_mappable;
      bits += pe.bits;
    }
    return bits > 64 ? ac::pdo_too_long : 0;
  }

  std::uint32_t write_object(std::uint16_t index, std::uint8_t sub, const std::uint8_t* data, std::size_t n) noexcept {
    if (abort_value && index == abort_index && sub == abort_sub) return abort_value;
    Entry* e = find(index, sub);
    if (!e) return has_index(index) ? ac::no_subindex : ac::no_object;
    if (e->access != Rw) return ac::read_only;
    if (e->size == 0 ? n > e->data.size() : n != e->size)
      return e->size == 0 || n > e->size ? ac::too_long : ac::too_short;
    std::uint32_t v = get_le(data, static_cast<int>(std::min<std::size_t>(n, 4)));
    const bool is_comm = (index >= od::rpdo_comm && index < od::rpdo_comm + 4) || (index >= od::tpdo_comm && index < od::tpdo_comm + 4);
    const bool is_map = (index >= od::rpdo_map && index < od::rpdo_map + 4) || (index >= od::tpdo_map && index < od::tpdo_map + 4);
    if (is_comm && sub == 1) {
      const std::uint32_t old = e->u32();
      if (!(old & cob::invalid) && !(v & cob::invalid) && (old & 0x7FF) != (v & 0x7FF)) return ac::bad_value;
    }
    if (is_map) {
      if (map_ro) return ac::read_only;
      const auto comm = static_cast<std::uint16_t>(index - 0x200);
      if (!(find(comm, 1)->u32() & cob::invalid)) return ac::unsupported_access;
      if (sub == 0) {
        const std::uint8_t old = static_cast<std::uint8_t>(e->u32());
        e->set(v);  // validate with the new count in place
        const std::uint32_t r = v ? check_mapping(index, static_cast<std::uint8_t>(v)) : 0;
        if (r) e->set(old);
        return r;
      }
      if (find(index, 0)->u32() != 0) return ac::unsupported_access;
    }
    if (index == od::modes_of_operation) {
      const auto m = static_cast<std::int8_t>(v);
      if (last_cw & cw::halt) return ac::device_state;
      if (!(prm.supported_modes & supported_mode_bit(m)) || (refused_modes & supported_mode_bit(m))) return ac::bad_value;
      e->set(v);
      if (!mode_stuck) mode_disp->set(v);
      return 0;
    }
    if (e->size == 0) {
      std::memcpy(e->data.data(), data, n);
      e->len = static_cast<std::uint8_t>(n);
    } else {
      e->set(v);
    }
    if (index == od::controlword) apply_controlword(static_cast<std::uint16_t>(v));
    if (index == od::producer_heartbeat) next_hb = now + std::chrono::milliseconds(v);
    return 0;
  }

  std::uint32_t read_object(std::uint16_t index, std::uint8_t sub, const Entry*& out) noexcept {
    if (abort_value && !abort_writes_only && index == abort_index && sub == abort_sub) return abort_value;
    refresh();
    const Entry* e = find(index, sub);
    if (!e) return has_index(index) ? ac::no_subindex : ac::no_object;
    out = e;
    return 0;
  }

  // ------------------------------------------------------------ SDO server
  void respond(const Frame& f) noexcept {
    if (sdo_delay.count() <= 0) return send(f);
    if (late_n < late.size()) late[late_n++] = {f, now + sdo_delay};
  }
  Frame sdo_frame(std::uint8_t b0, std::uint16_t index, std::uint8_t sub) const noexcept {
    Frame f = can::make_frame(cob::sdo_tx + prm.node, 8);
    f.data[0] = b0;
    f.data[1] = static_cast<std::uint8_t>(index);
    f.data[2] = static_cast<std::uint8_t>(index >> 8);
    f.data[3] = sub;
    return f;
  }
  void sdo_abort(std::uint16_t index, std::uint8_t sub, std::uint32_t code) noexcept {
    Frame f = sdo_frame(0x80, index, sub);
    put_le(&f.data[4], code, 4);
    sdo = Sdo::Idle;
    respond(f);
  }

  void on_sdo(const Frame& f) noexcept {
    if (f.len != 8) return;  // CiA 301: SDO frames are 8 bytes; anything else is ignored
    const std::uint8_t b0 = f.data[0];
    const auto index = static_cast<std::uint16_t>(f.data[1] | f.data[2] << 8);
    const std::uint8_t sub = f.data[3];
    switch (b0 >> 5) {
      case 1: {  // initiate download
        if (b0 & 0x02) {
          const std::size_t n = (b0 & 0x01) ? 4 - ((b0 >> 2) & 3) : 4;
          const std::uint32_t r = write_object(index, sub, &f.data[4], n);
          if (r) return sdo_abort(index, sub, r);
          sdo = Sdo::Idle;
          return respond(sdo_frame(0x60, index, sub));
        }
        Entry* e = find(index, sub);
        if (!e) return sdo_abort(index, sub, has_index(index) ? ac::no_subindex : ac::no_object);
        if (e->access != Rw) return sdo_abort(index, sub, ac::read_only);
        const std::uint32_t size = (b0 & 1) ? get_le(&f.data[4], 4) : 0;
        if (size > sdo_buf.size()) return sdo_abort(index, sub, ac::too_long);
        sdo = Sdo::Download;
        sdo_index = index;
        sdo_sub = sub;
        sdo_toggle = false;
        sdo_len = size;
        sdo_pos = 0;
        return respond(sdo_frame(0x60, index, sub));
      }
      case 0: {  // download segment
        if (sdo != Sdo::Download) return sdo_abort(index, sub, ac::bad_command);
        if (((b0 >> 4) & 1) != (sdo_toggle ? 1 : 0)) return sdo_abort(sdo_index, sdo_sub, ac::toggle);
        const std::size_t n = 7 - ((b0 >> 1) & 7);
        if (sdo_pos + n > sdo_buf.size()) return sdo_abort(sdo_index, sdo_sub, ac::too_long);
        std::memcpy(sdo_buf.data() + sdo_pos, &f.data[1], n);
        sdo_pos += n;
        Frame r = can::make_frame(cob::sdo_tx + prm.node, 8);
        r.data[0] = static_cast<std::uint8_t>(0x20 | (sdo_toggle ? 0x10 : 0));
        sdo_toggle = !sdo_toggle;
        if (b0 & 1) {
          if (sdo_len && sdo_pos != sdo_len) return sdo_abort(sdo_index, sdo_sub, ac::length_mismatch);
          const std::uint32_t w = write_object(sdo_index, sdo_sub, sdo_buf.data(), sdo_pos);
          if (w) return sdo_abort(sdo_index, sdo_sub, w);
          sdo = Sdo::Idle;
        }
        return respond(r);
      }
      case 2: {  // initiate upload
        const Entry* e = nullptr;
        const std::uint32_t r = read_object(index, sub, e);
        if (r) return sdo_abort(index, sub, r);
        if (e->len <= 4 && e->len > 0) {
          Frame g = sdo_frame(static_cast<std::uint8_t>(0x43 | (4 - e->len) << 2), index, sub);
          std::memcpy(&g.data[4], e->data.data(), e->len);
          sdo = Sdo::Idle;
          return respond(g);
        }
        sdo = Sdo::Upload;
        sdo_index = index;
        sdo_sub = sub;
        sdo_toggle = false;
        sdo_len = e->len;
        sdo_pos = 0;
        std::memcpy(sdo_buf.data(), e->data.data(), e->len);
        Frame g = sdo_frame(0x41, index, sub);
        put_le(&g.data[4], static_cast<std::uint32_t>(sdo_len), 4);
        return respond(g);
      }
      case 3: {  // upload segment
        if (sdo != Sdo::Upload) return sdo_abort(index, sub, ac::bad_command);
        if (((b0 >> 4) & 1) != (sdo_toggle ? 1 : 0)) return sdo_abort(sdo_index, sdo_sub, ac::toggle);
        const std::size_t n = std::min<std::size_t>(7, sdo_len - sdo_pos);
        const bool last = sdo_pos + n == sdo_len;
        Frame g = can::make_frame(cob::sdo_tx + prm.node, 8);
        g.data[0] = static_cast<std::uint8_t>((sdo_toggle ? 0x10 : 0) | (7 - n) << 1 | (last ? 1 : 0));
        std::memcpy(&g.data[1], sdo_buf.data() + sdo_pos, n);
        sdo_pos += n;
        sdo_toggle = !sdo_toggle;
        if (last) sdo = Sdo::Idle;
        return respond(g);
      }
      case 4:  // abort from the client
        sdo = Sdo::Idle;
        return;
      default:
        return sdo_abort(index, sub, ac::bad_command);
    }
  }

  // ------------------------------------------------------------ NMT, PDO, SYNC
  void reset(bool communication_only, Nanos t) noexcept {
    if (communication_only) {
      for (std::size_t i = 0; i < od.size(); ++i)
        if (od[i].index < 0x2000) od[i] = od_defaults[i];
    } else {
      od = od_defaults;  // same size: copies in place, no allocation
      state = Cia402State::NotReadyToSwitchOn;
      fault_persistent = false;
      last_cw = 0;
    }
    rx = {};
    tx_count = {};
    master_hb_seen = false;
    sdo = Sdo::Idle;
    late_n = 0;
    nmt = kNmtBooting;
    booting = true;
    boot_at = t + prm.boot_delay;
  }

  void on_nmt(const Frame& f) noexcept {
    if (f.len < 2 || (f.data[1] != 0 && f.data[1] != prm.node)) return;
    if (nmt == kNmtBooting) return;
    switch (static_cast<NmtCommand>(f.data[0])) {
      case NmtCommand::Start: nmt = static_cast<std::uint8_t>(NmtState::Operational); break;
      case NmtCommand::Stop: nmt = static_cast<std::uint8_t>(NmtState::Stopped); break;
      case NmtCommand::EnterPreOperational: nmt = static_cast<std::uint8_t>(NmtState::PreOperational); break;
      case NmtCommand::ResetNode: reset(false, now); break;
      case NmtCommand::ResetCommunication: reset(true, now); break;
    }
  }

  void on_rpdo(int k, const Frame& f) noexcept {
    const auto map = static_cast<std::uint16_t>(od::rpdo_map + k);
    int bytes = 0;
    const auto count = find(map, 0)->u32();
    for (std::uint8_t s = 1; s <= count; ++s) bytes += PdoEntry::decode(find(map, s)->u32()).bits / 8;
    if (f.len < bytes) return emcy(0x8210, 0x10);  // PDO not processed due to length error
    ++rpdo_count;
    rx[k].fresh = true;
    rx[k].len = f.len;
    rx[k].data = f.data;
    const auto type = find(static_cast<std::uint16_t>(od::rpdo_comm + k), 2)->u32();
    if (type > 240) apply_rpdo(k);  // asynchronous: applies at once
  }

  void apply_rpdo(int k) noexcept {
    const auto map = static_cast<std::uint16_t>(od::rpdo_map + k);
    const auto count = find(map, 0)->u32();
    int off = 0;
    for (std::uint8_t s = 1; s <= count; ++s) {
      const PdoEntry pe = PdoEntry::decode(find(map, s)->u32());
      Entry* e = find(pe.index, pe.sub);
      const int nb = pe.bits / 8;
      if (e && off + nb <= 8) {
        const std::uint32_t v = get_le(&rx[k].data[off], nb);
        if (e == cw) {
          e->set(v);
          apply_controlword(static_cast<std::uint16_t>(v));
        } else if (e == mode_op) {
          write_object(pe.index, pe.sub, &rx[k].data[off], nb);
        } else {
          e->set(v);
        }
      }
      off += nb;
    }
    rx[k].fresh = false;
  }

  void on_sync() noexcept {
    if (nmt != static_cast<std::uint8_t>(NmtState::Operational)) return;
    SyncRecord& r = sync_rec;
    ++r.count;
    r.rpdo_fresh = false;
    // Latch the RPDOs that arrived in the last period, then sample and send.
    const double here = prev_target + std::min(2.0, t_sync / period()) * (cur_target - prev_target);
    for (int k = 0; k < 4; ++k) {
      const auto type = find(static_cast<std::uint16_t>(od::rpdo_comm + k), 2)->u32();
      const bool valid = !(find(static_cast<std::uint16_t>(od::rpdo_comm + k), 1)->u32() & cob::invalid);
      if (valid && rx[k].fresh && type <= 240) {
        apply_rpdo(k);
        r.rpdo_fresh = true;
      }
    }
    prev_target = state == Cia402State::OperationEnabled ? here : static_cast<std::int32_t>(target_pos->u32());
    cur_target = static_cast<std::int32_t>(target_pos->u32());
    t_sync = 0;
    r.controlword = static_cast<std::uint16_t>(cw->u32());
    r.target_position = static_cast<std::int32_t>(target_pos->u32());
    r.torque_offset = static_cast<std::int16_t>(tq_off->u32());
    r.target_torque = static_cast<std::int16_t>(target_tq->u32());
    refresh();
    r.statusword = static_cast<std::uint16_t>(sw->u32());
    r.position = static_cast<std::int32_t>(pos->u32());
    r.torque = static_cast<std::int16_t>(tq->u32());
    r.tpdo_sent = false;
    for (int k = 0; k < 4; ++k) {
      const std::uint32_t id = find(static_cast<std::uint16_t>(od::tpdo_comm + k), 1)->u32();
      const std::uint32_t type = find(static_cast<std::uint16_t>(od::tpdo_comm + k), 2)->u32();
      if ((id & cob::invalid) || type == 0 || type > 240) continue;
      if (++tx_count[k] < type) continue;
      tx_count[k] = 0;
      const auto map = static_cast<std::uint16_t>(od::tpdo_map + k);
      const auto count = find(map, 0)->u32();
      Frame f = can::make_frame(id & 0x7FF, 0);
      int off = 0;
      for (std::uint8_t s = 1; s <= count; ++s) {
        const PdoEntry pe = PdoEntry::decode(find(map, s)->u32());
        const Entry* e = find(pe.index, pe.sub);
        const int nb = pe.bits / 8;
        if (e && off + nb <= 8) put_le(&f.data[off], e->u32(), nb);
        off += nb;
      }
      f.len = static_cast<std::uint8_t>(std::min(8, off) - (short_tpdo && off > 0 ? 1 : 0));
      send(f);
      r.tpdo_sent = true;
    }
  }

  void handle(const Frame& f, Nanos t) noexcept {
    now = t;
    if (silent || f.error || f.extended || f.rtr) return;
    if (f.id == cob::nmt) return on_nmt(f);
    if (nmt == kNmtBooting) return;
    const std::uint32_t hc = hb_consumer->u32();
    if (hc && f.id == cob::heartbeat + ((hc >> 16) & 0x7F)) {
      master_hb_seen = true;
      master_hb = t;
      return;
    }
    const bool stopped = nmt == static_cast<std::uint8_t>(NmtState::Stopped);
    if (f.id == cob::sync) return on_sync();
    if (stopped) return;
    if (f.id == cob::sdo_rx + prm.node) return on_sdo(f);
    if (nmt != static_cast<std::uint8_t>(NmtState::Operational)) return;
    for (int k = 0; k < 4; ++k) {
      const std::uint32_t id = find(static_cast<std::uint16_t>(od::rpdo_comm + k), 1)->u32();
      if (!(id & cob::invalid) && (id & 0x7FF) == f.id) return on_rpdo(k, f);
    }
  }

  void tick(Nanos t) noexcept {
    now = t;
    if (booting && t >= boot_at) {
      booting = false;
      if (boots) {
        nmt = static_cast<std::uint8_t>(NmtState::PreOperational);
        if (state == Cia402State::NotReadyToSwitchOn) state = Cia402State::SwitchOnDisabled;
        send(can::make_frame(cob::heartbeat + prm.node, 1, {0x00}));
        next_hb = t + std::chrono::milliseconds(hb_time->u32());
      }
    }
    if (nmt != kNmtBooting && hb_on && hb_time->u32() > 0 && t >= next_hb) {
      send(can::make_frame(cob::heartbeat + prm.node, 1, {nmt}));
      next_hb += std::chrono::milliseconds(hb_time->u32());
      if (next_hb <= t) next_hb = t + std::chrono::milliseconds(hb_time->u32());
    }
    // Heartbeat consumer 0x1016: the master went silent -> EMCY 0x8130 and a fault.
    const std::uint32_t hc = hb_consumer->u32();
    if (hc && (hc & 0xFFFF) && master_hb_seen && nmt == static_cast<std::uint8_t>(NmtState::Operational) &&
        t - master_hb > std::chrono::milliseconds(hc & 0xFFFF)) {
      master_hb_seen = false;
      fault_persistent = false;
      enter_fault_reaction(0x8130);
    }
    std::size_t keep = 0;
    for (std::size_t i = 0; i < late_n; ++i) {
      if (late[i].at <= t) send(late[i].f);
      else late[keep++] = late[i];
    }
    late_n = keep;
    // Braking states end once the motor stands still.
    if (std::fabs(vel_rad) < 1e-2) {
      if (state == Cia402State::FaultReactionActive) state = Cia402State::Fault;
      if (state == Cia402State::QuickStopActive && qs_option->s32() < 5 && qs_option->s32() != 0)
        state = Cia402State::SwitchOnDisabled;
    }
  }

  double torque(double dt) noexcept {
    const double j = prm.inertia, wn = 2 * std::numbers::pi * prm.bandwidth;
    const double kp = j * wn * wn, kd = 2 * prm.damping * j * wn;
    const double brake = -vel_rad * j / 0.005;  // stop with a 5 ms time constant, saturating at max torque
    double tau = 0;
    using S = Cia402State;
    if (state == S::OperationEnabled) {
      if (last_cw & cw::halt) {
        tau = brake;
      } else if (mode() == mode_csp) {
        t_sync += dt;
        const double T = period();
        // Linear interpolation to the target over one period, extrapolated
        // (at most one more period) if the next SYNC is late: the reference
        // velocity never drops to zero between two setpoints.
        const double a = std::min(2.0, t_sync / T);
        const double ref = (prev_target + a * (cur_target - prev_target)) * rad_per_count();
        const double wref = (cur_target - prev_target) / T * rad_per_count();
        tau = kp * (ref - angle) + kd * (wref - vel_rad) +
              static_cast<std::int16_t>(tq_off->u32()) * prm.rated_torque / 1000.0;
      } else if (mode() == mode_cst) {
        tau = static_cast<std::int16_t>(target_tq->u32()) * prm.rated_torque / 1000.0;
      }
    } else if (state == S::QuickStopActive || state == S::FaultReactionActive) {
      tau = brake;
    }
    const double m = max_torque_nm();
    applied = std::clamp(tau, -m, m);
    return applied;
  }
};

SimDrive::SimDrive(can::Bus& bus, const DriveParams& p) {
  if (p.node < 1 || p.node > 127) throw std::invalid_argument("sim drive: node id must be 1..127");
  if (!(p.counts_per_rev > 0) || !(p.rated_torque > 0) || !(p.inertia > 0) || !(p.max_torque > 0))
    throw std::invalid_argument("sim drive: counts_per_rev, rated_torque, max_torque and inertia must be > 0");
  p_ = std::make_unique<Impl>(bus, p);
}
SimDrive::~SimDrive() = default;

void SimDrive::power_on(Nanos now) noexcept { p_->now = now; p_->reset(false, now); }
void SimDrive::process(Nanos now) noexcept {
  Frame f;
  for (int i = 0; i < 4096 && p_->bus.poll(f) == can::RecvStatus::Ok; ++i) p_->handle(f, now);
  p_->tick(now);
}
void SimDrive::handle(const Frame& f, Nanos now) noexcept { p_->handle(f, now); }
void SimDrive::tick(Nanos now) noexcept { p_->tick(now); }

double SimDrive::torque(double dt) noexcept { return p_->torque(dt); }
void SimDrive::set_feedback(double angle, double velocity, double measured) noexcept {
  p_->angle = angle;
  p_->vel_rad = velocity;
  p_->meas_torque = measured;
}
void SimDrive::step_motor(double dt, double load) noexcept {
  if (!(dt > 0)) return;
  const int n = std::max(1, static_cast<int>(std::ceil(dt / 50e-6)));
  const double h = dt / n;
  Impl& d = *p_;
  for (int i = 0; i < n; ++i) {
    const double tau = d.torque(h);
    const double fr = d.prm.coulomb * std::tanh(d.vel_rad / 0.05) + d.prm.viscous * d.vel_rad;
    d.vel_rad += (tau - fr + load) / d.prm.inertia * h;
    d.angle += d.vel_rad * h;
    d.meas_torque = tau;
  }
}

std::uint8_t SimDrive::node() const noexcept { return p_->prm.node; }
Cia402State SimDrive::state() const noexcept { return p_->state; }
NmtState SimDrive::nmt_state() const noexcept {
  return p_->nmt == kNmtBooting ? NmtState::Unknown : static_cast<NmtState>(p_->nmt);
}
std::uint16_t SimDrive::statusword() const noexcept { return p_->statusword(); }
std::int8_t SimDrive::mode() const noexcept { return p_->mode(); }
double SimDrive::angle() const noexcept { return p_->angle; }
double SimDrive::velocity() const noexcept { return p_->vel_rad; }
double SimDrive::applied_torque() const noexcept { return p_->applied; }
std::int32_t SimDrive::position_counts() const noexcept { return p_->counts(); }
const SyncRecord& SimDrive::last_sync() const noexcept { return p_->sync_rec; }
std::uint32_t SimDrive::emcy_sent() const noexcept { return p_->emcy_count; }
std::uint32_t SimDrive::rpdos() const noexcept { return p_->rpdo_count; }

std::uint32_t SimDrive::read(std::uint16_t index, std::uint8_t sub, std::uint32_t& value) noexcept {
  const Entry* e = nullptr;
  const std::uint32_t r = p_->read_object(index, sub, e);
  if (!r) value = e->u32();
  return r;
}
std::uint32_t SimDrive::write(std::uint16_t index, std::uint8_t sub, std::uint32_t value) noexcept {
  const Entry* e = p_->find(index, sub);
  std::uint8_t b[4];
  put_le(b, value, 4);
  return p_->write_object(index, sub, b, e && e->size ? e->size : 4);
}

void SimDrive::inject_fault(std::uint16_t code, bool persistent) noexcept {
  p_->fault_persistent = persistent;
  p_->enter_fault_reaction(code);
}
void SimDrive::clear_fault_condition() noexcept { p_->fault_persistent = false; }
void SimDrive::set_heartbeat(bool on) noexcept { p_->hb_on = on; }
void SimDrive::set_boots(bool boots) noexcept { p_->boots = boots; }
void SimDrive::set_silent(bool s) noexcept { p_->silent = s; }
void SimDrive::refuse_mode(std::int8_t mode) noexcept { p_->refused_modes |= supported_mode_bit(mode); }
void SimDrive::set_mode_display_stuck(bool s) noexcept { p_->mode_stuck = s; }
void SimDrive::set_sdo_delay(Nanos d) noexcept { p_->sdo_delay = d; }
void SimDrive::inject_sdo_abort(std::uint16_t index, std::uint8_t sub, std::uint32_t code, bool writes_only) noexcept {
  p_->abort_writes_only = writes_only;
  p_->abort_index = index;
  p_->abort_sub = sub;
  p_->abort_value = code;
}
void SimDrive::set_mapping_read_only(bool ro) noexcept { p_->map_ro = ro; }
void SimDrive::force_status_bits(std::uint16_t set, std::uint16_t clear) noexcept {
  p_->force_set = set;
  p_->force_clear = clear;
}
void SimDrive::set_short_tpdo(bool on) noexcept { p_->short_tpdo = on; }

}  // namespace lindelta::sim
