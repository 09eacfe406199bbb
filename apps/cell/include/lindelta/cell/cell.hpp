// The resident controller of `lindelta_ctrl serve`: the control cycle on its
// own thread (cycle.hpp), the cell thread that answers the clients' calls,
// feeds the cycle through lock-free rings and publishes what comes back, a
// planner thread that plans jobs off both, the record's logger thread, and
// the server's own threads (lindelta::serve). docs/serve.md is the protocol.
//
//   cell::Cell cell(setup, options);   // bus (or simulated rig), controller, server
//   cell.start();                      // bring-up (blocks), threads, listening
//   int status = cell.run(stop);       // until `shutdown` or *stop (a signal)
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "lindelta/config/load.hpp"
#include "lindelta/serve/server.hpp"
#include "lindelta/sim/rig.hpp"

namespace lindelta::cell {

// The application error codes (docs/serve.md: Application error codes).
namespace err {
inline constexpr int not_enabled = 1, not_homed = 2, unreachable = 3, busy = 4, faulted = 5, wrong_state = 6,
                     cancelled = 7, shutting_down = 8, timeout = 9, not_available = 10;
}

struct CellOptions {
  std::string bus = "sim";          // "sim" or a SocketCAN interface
  std::string out_dir = "out/serve";
  serve::Options server;            // listen, token file, static files; limits from the config's serve:
  bool pace = true;                 // sim only: false runs cycles back to back (soak tests)
  bool realtime = true;
  Vec3 sim_start{0.0, 0.0, -0.85};  // where the simulated robot stands at power-on
  std::size_t (*probe)() noexcept = nullptr;  // tests: run on the cycle thread after every cycle
  void (*sim_hook)(sim::Rig&) noexcept = nullptr;  // tests: the same, with the simulated rig (faults)
  std::function<void(std::string_view)> log;  // one line per event (default: stderr)
};

class Cell {
 public:
  Cell(const Setup& setup, const CellOptions& options);
  ~Cell();
  Cell(const Cell&) = delete;
  Cell& operator=(const Cell&) = delete;

  // Brings the bus up (throws canopen::BringUpError naming the node), listens
  // (throws serve::ConfigError naming the address), then opens the record
  // (io::WriteError naming the file) and starts the cycle.
  void start();
  std::uint16_t port() const;
  // Serves until `shutdown` was called or *signal turned non-zero (its
  // number); a second signal quick-stops. Then: stop on the path, power off,
  // leave the bus, close the record. Returns the exit status (0).
  int run(const std::atomic<int>* signal, const std::atomic<int>* signals = nullptr);
  // For tests: the cycle thread's probe value (allocations) and its cycles.
  std::size_t probed() const noexcept;
  std::uint64_t cycles() const noexcept;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace lindelta::cell
