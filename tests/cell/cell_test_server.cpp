// `lindelta_ctrl serve` for the cell's tests, with every allocation of the
// process counted (tests/support/count_allocations): the cycle thread's
// count is read after every cycle. A line "mark" on stdin takes the count
// as the baseline; at exit it prints "cycle allocations since mark: N
// (cycles C)". "fault AXIS CODE" and "reboot AXIS" make a simulated drive
// fault with that EMCY or reset. Same options as the subcommand (--config, --listen, --out,
// --token-file, --static, --no-pace).
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <thread>

#ifdef LINDELTA_COUNT_ALLOCATIONS
#include "support/count_allocations.hpp"
#endif
#include "lindelta/cell/cell.hpp"
#include "lindelta/config/load.hpp"

namespace {
std::atomic<int> g_signal{0}, g_count{0};
// "fault AXIS CODE" on stdin: that simulated drive faults with that EMCY code (in the next cycle).
std::atomic<int> g_fault_axis{-1};
// "reboot AXIS" on stdin: that simulated drive resets as after a watchdog (silent, then its boot-up).
std::atomic<int> g_reboot_axis{-1};
std::atomic<unsigned> g_fault_code{0};
// "allocate" on stdin: the cycle thread allocates once (the allocation test's
// check that its counter sees that thread).
std::atomic<bool> g_allocate{false};
void sim_hook(lindelta::sim::Rig& rig) noexcept {
  if (g_allocate.exchange(false)) {
    void* p = std::malloc(64);
    asm volatile("" : : "r"(p) : "memory");
    std::free(p);
  }
  const int axis = g_fault_axis.exchange(-1);
  if (axis >= 0) rig.drive(axis).inject_fault(static_cast<std::uint16_t>(g_fault_code.load()));
  const int reboot = g_reboot_axis.exchange(-1);
  if (reboot >= 0) rig.drive(reboot).reboot(rig.now());
}
extern "C" void on_signal(int s) {
  int none = 0;
  g_signal.compare_exchange_strong(none, s);
  g_count.fetch_add(1);
}
#ifdef LINDELTA_COUNT_ALLOCATIONS
std::size_t probe() noexcept { return lindelta::test::thread_allocation_count(); }
#else
std::size_t probe() noexcept { return 0; }  // a sanitizer build: nothing counted
#endif
}  // namespace

int main(int argc, char** argv) {
  std::string config = LINDELTA_SOURCE_DIR "/config/lindelta.yaml";
  lindelta::cell::CellOptions o;
  o.server.listen = "127.0.0.1:0";
  o.realtime = false;
  o.probe = probe;
  o.sim_hook = sim_hook;
  for (int i = 1; i + 1 < argc || (i < argc && std::strcmp(argv[i], "--no-pace") == 0); ++i) {
    const std::string a = argv[i];
    if (a == "--no-pace") o.pace = false;
    else if (a == "--config") config = argv[++i];
    else if (a == "--listen") o.server.listen = argv[++i];
    else if (a == "--out") o.out_dir = argv[++i];
    else if (a == "--token-file") o.server.token_file = argv[++i];
    else if (a == "--static") o.server.static_dir = argv[++i];
    else return std::fprintf(stderr, "unknown option %s\n", a.c_str()), 2;
  }
  for (int s : {SIGINT, SIGTERM, SIGHUP}) std::signal(s, on_signal);
  try {
    const lindelta::Setup setup = lindelta::load_setup(config);
    lindelta::cell::Cell cell(setup, o);
    cell.start();
    std::printf("listening %u\n", cell.port());
    std::fflush(stdout);
    std::atomic<std::size_t> mark{0};
    std::atomic<bool> marked{false};
    std::thread reader([&] {
      std::string line;
      while (std::getline(std::cin, line))
        if (line.rfind("fault ", 0) == 0) {
          unsigned axis = 0, code = 0;
          if (std::sscanf(line.c_str(), "fault %u %x", &axis, &code) == 2 && axis < 3) {
            g_fault_code = code;
            g_fault_axis = static_cast<int>(axis);
          }
        } else if (unsigned axis = 0; std::sscanf(line.c_str(), "reboot %u", &axis) == 1 && axis < 3) {
          g_reboot_axis = static_cast<int>(axis);
        } else if (line == "allocate") {
          g_allocate = true;
        } else if (line == "mark") {
          mark = cell.probed();
          marked = true;
          std::printf("marked %zu\n", mark.load());
          std::fflush(stdout);
        }
    });
    reader.detach();
    const int status = cell.run(&g_signal, &g_count);
    std::printf("cycle allocations since mark: %zu (marked %d, cycles %llu)\n", cell.probed() - mark.load(),
                marked.load() ? 1 : 0, static_cast<unsigned long long>(cell.cycles()));
    std::fflush(stdout);
    return status;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cell_test_server: %s\n", e.what());
    return 1;
  }
}
