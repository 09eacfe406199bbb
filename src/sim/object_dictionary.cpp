#include "object_dictionary.hpp"

#include <cstring>

#include "lindelta/canopen/sdo_abort.hpp"

namespace lindelta::sim::detail {

namespace ac = canopen::abort_code;

void ObjectDictionary::add(std::uint16_t index, std::uint8_t sub, std::uint8_t size, Access a, std::uint32_t value,
                           bool mappable) {
  Entry e;
  e.index = index;
  e.sub = sub;
  e.size = size;
  e.access = a;
  e.mappable = mappable;
  e.len = size;
  e.set(value);
  entries_.push_back(e);
}

void ObjectDictionary::add_string(std::uint16_t index, std::uint8_t sub, Access a, const char* text) {
  Entry e;
  e.index = index;
  e.sub = sub;
  e.access = a;
  e.len = static_cast<std::uint8_t>(std::min<std::size_t>(std::strlen(text), e.data.size()));
  std::memcpy(e.data.data(), text, e.len);
  entries_.push_back(e);
}

void ObjectDictionary::add_domain(std::uint16_t index, std::uint8_t sub) {
  Entry e;
  e.index = index;
  e.sub = sub;
  entries_.push_back(e);
}

void ObjectDictionary::freeze() { defaults_ = entries_; }

Entry* ObjectDictionary::find(std::uint16_t index, std::uint8_t sub) noexcept {
  for (Entry& e : entries_)
    if (e.index == index && e.sub == sub) return &e;
  return nullptr;
}

const Entry* ObjectDictionary::find(std::uint16_t index, std::uint8_t sub) const noexcept {
  for (const Entry& e : entries_)
    if (e.index == index && e.sub == sub) return &e;
  return nullptr;
}

std::uint32_t ObjectDictionary::u32(std::uint16_t index, std::uint8_t sub) const noexcept {
  const Entry* e = find(index, sub);
  return e ? e->u32() : 0;
}

std::uint32_t ObjectDictionary::missing(std::uint16_t index) const noexcept {
  for (const Entry& e : entries_)
    if (e.index == index) return ac::no_subindex;
  return ac::no_object;
}

std::uint32_t ObjectDictionary::check_write(std::uint16_t index, std::uint8_t sub, std::size_t n, Entry*& out) noexcept {
  Entry* e = find(index, sub);
  if (!e) return missing(index);
  if (e->access != Access::Rw) return ac::read_only;
  if (e->size == 0 ? n > e->data.size() : n != e->size) return e->size == 0 || n > e->size ? ac::too_long : ac::too_short;
  out = e;
  return 0;
}

void ObjectDictionary::store(Entry& e, const std::uint8_t* data, std::size_t n) noexcept {
  if (e.size == 0) {
    std::memcpy(e.data.data(), data, n);
    e.len = static_cast<std::uint8_t>(n);
  } else {
    e.set(canopen::get_le(data, static_cast<int>(std::min<std::size_t>(n, 4))));
  }
}

void ObjectDictionary::restore(bool communication_only) noexcept {
  if (!communication_only) {
    entries_ = defaults_;  // same size: copies in place, no allocation
    return;
  }
  for (std::size_t i = 0; i < entries_.size(); ++i)
    if (entries_[i].index < 0x2000) entries_[i] = defaults_[i];
}

}  // namespace lindelta::sim::detail
