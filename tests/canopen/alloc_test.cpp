// Zero heap allocations on the cycle path: global operator new/delete and
// malloc/calloc/realloc are replaced in this binary and counted while armed.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "rig.hpp"

extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void __libc_free(void*);

namespace {
std::atomic<bool> armed{false};
std::atomic<long> allocations{0};
void count() noexcept {
  if (armed.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" {
void* malloc(std::size_t n) { count(); return __libc_malloc(n); }
void* calloc(std::size_t a, std::size_t b) { count(); return __libc_calloc(a, b); }
void* realloc(void* p, std::size_t n) { count(); return __libc_realloc(p, n); }
void free(void* p) { __libc_free(p); }
}
void* operator new(std::size_t n) {
  count();
  if (void* p = __libc_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }

using namespace lindelta;
using lindelta::canopen::DriveMode;
using lindelta::test::Rig;
using lindelta::test::rig_config;

TEST(Allocations, CountingWorks) {
  armed = true;
  auto* v = new std::vector<int>(100);
  armed = false;
  delete v;
  EXPECT_GE(allocations.load(), 2);
  allocations = 0;
}

TEST(Allocations, NoneOverTenThousandCyclesIncludingAFaultAndReset) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.bring_up();
  ASSERT_GE(rig.enable_all(), 0);
  double start = rig.proxy(0).feedback().position;
  allocations = 0;
  armed = true;
  for (int k = 0; k < 10000; ++k) {
    if (k == 3000) rig.drive(1).inject_fault(0x2310);
    if (k == 3010) rig.proxy(1).request_fault_reset();
    if (k == 3020) rig.proxy(1).request_enable();
    if (k == 6000) rig.drive(2).set_heartbeat(false);
    rig.cycle([&] {
      for (std::size_t i = 0; i < rig.master->size(); ++i)
        rig.proxy(static_cast<int>(i)).set_position(start + 1e-6 * (k % 1000), 0.0);
      (void)rig.master->healthy();
      (void)rig.master->reason();
    });
  }
  armed = false;
  EXPECT_EQ(allocations.load(), 0);
  // The run did what it should (so the zero above counts for something).
  EXPECT_EQ(rig.master->stats().cycles, 10000u + 4u);
  EXPECT_TRUE(rig.proxy(0).healthy()) << rig.proxy(0).reason();
  EXPECT_TRUE(rig.proxy(1).enabled());
  EXPECT_TRUE(rig.proxy(2).health().heartbeat_lost);
}
