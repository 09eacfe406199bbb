#include "lindelta/canopen/emcy.hpp"

#include "lindelta/canopen/objects.hpp"

namespace lindelta::canopen {

bool decode_emcy(const can::Frame& f, Emcy& out) noexcept {
  if (f.rtr || f.error || f.len < 3) return false;
  out = Emcy{};
  out.code = static_cast<std::uint16_t>(f.data[0] | f.data[1] << 8);
  out.register_ = f.data[2];
  for (int i = 3; i < f.len && i < 8; ++i) out.vendor[i - 3] = f.data[i];
  return true;
}

can::Frame encode_emcy(std::uint8_t node, const Emcy& e) noexcept {
  can::Frame f = can::make_frame(cob::emcy + node, 8);
  f.data[0] = static_cast<std::uint8_t>(e.code);
  f.data[1] = static_cast<std::uint8_t>(e.code >> 8);
  f.data[2] = e.register_;
  for (int i = 0; i < 5; ++i) f.data[3 + i] = e.vendor[i];
  return f;
}

EmcyClass emcy_class(std::uint16_t code) noexcept {
  // The classes of CiA 301 table 21 by high byte; device profiles (CiA 402)
  // define sub-codes inside them (0x5530, 0x7121, 0x8611), so the nibble rules.
  const unsigned hi = code >> 8;
  if (hi == 0x00) return EmcyClass::ErrorReset;
  if (hi == 0x81) return EmcyClass::Communication;
  if (hi == 0x82) return EmcyClass::Protocol;
  if (hi == 0xFF) return EmcyClass::DeviceSpecific;
  switch (hi >> 4) {
    case 0x1: return EmcyClass::Generic;
    case 0x2: return EmcyClass::Current;
    case 0x3: return EmcyClass::Voltage;
    case 0x4: return EmcyClass::Temperature;
    case 0x5: return EmcyClass::DeviceHardware;
    case 0x6: return EmcyClass::DeviceSoftware;
    case 0x7: return EmcyClass::AdditionalModules;
    case 0x8: return EmcyClass::Monitoring;
    case 0x9: return EmcyClass::External;
    case 0xF: return EmcyClass::AdditionalFunctions;
    default: return EmcyClass::Unknown;
  }
}

bool emcy_stops(const EmcyPolicy& p, const Emcy& e, bool drive_in_fault) noexcept {
  if (e.code == 0x0000) return false;
  return drive_in_fault || (e.register_ & p.stop_register_bits) || (p.stop_classes & EmcyPolicy::bit(emcy_class(e.code)));
}

std::string describe_error_register(std::uint8_t reg) {
  static constexpr const char* names[8] = {"generic", "current", "voltage", "temperature", "communication",
                                           "device profile", "reserved", "manufacturer"};
  std::string s;
  for (int b = 0; b < 8; ++b)
    if (reg & (1u << b)) s += (s.empty() ? "" : ", ") + std::string(names[b]);
  return s.empty() ? "none" : s;
}

}  // namespace lindelta::canopen
