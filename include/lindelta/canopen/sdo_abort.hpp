// SDO abort codes (CiA 301 §7.2.4.3.17) and their meaning as text.
#pragma once
#include <cstdint>

namespace lindelta::canopen {

namespace abort_code {
constexpr std::uint32_t toggle = 0x05030000;
constexpr std::uint32_t timeout = 0x05040000;
constexpr std::uint32_t bad_command = 0x05040001;
constexpr std::uint32_t out_of_memory = 0x05040005;
constexpr std::uint32_t unsupported_access = 0x06010000;
constexpr std::uint32_t write_only = 0x06010001;
constexpr std::uint32_t read_only = 0x06010002;
constexpr std::uint32_t no_object = 0x06020000;
constexpr std::uint32_t not_mappable = 0x06040041;
constexpr std::uint32_t pdo_too_long = 0x06040042;
constexpr std::uint32_t general_incompatibility = 0x06040043;
constexpr std::uint32_t length_mismatch = 0x06070010;
constexpr std::uint32_t too_long = 0x06070012;
constexpr std::uint32_t too_short = 0x06070013;
constexpr std::uint32_t no_subindex = 0x06090011;
constexpr std::uint32_t bad_value = 0x06090030;
constexpr std::uint32_t value_too_high = 0x06090031;
constexpr std::uint32_t value_too_low = 0x06090032;
constexpr std::uint32_t general = 0x08000000;
constexpr std::uint32_t device_state = 0x08000022;
}  // namespace abort_code

// The CiA 301 meaning of an abort code; "unknown abort code" if not in the table.
const char* describe_abort(std::uint32_t code) noexcept;

}  // namespace lindelta::canopen
