// What a PC's set-up means for a real-time loop, read from the running
// system (uname, /sys, /proc, getrlimit): the kernel's preemption model, the
// CPU frequency governor, isolated CPUs, and whether this process may use
// SCHED_FIFO and lock its memory. Each fact says what to change if it is not
// right for a 1 kHz controller.
#pragma once
#include <string>
#include <vector>

namespace lindelta::rt {

struct SystemFact {
  std::string name;    // "kernel", "governor", "isolated CPUs", "rtprio", "memlock"
  std::string value;   // what the system says
  bool ok = false;     // fine for a real-time controller as it is
  std::string change;  // what to change ("" if ok)
};

// `priority`: the SCHED_FIFO priority the controller asks for.
std::vector<SystemFact> system_facts(int priority);

}  // namespace lindelta::rt
