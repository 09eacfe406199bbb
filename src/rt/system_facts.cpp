#include "lindelta/rt/system_facts.hpp"

#include <sys/resource.h>
#include <sys/utsname.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace lindelta::rt {

namespace {

// The first line of a file, trailing whitespace removed; "" if unreadable.
std::string first_line(const std::string& path) {
  std::ifstream in(path);
  std::string s;
  std::getline(in, s);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

// Effective capability `bit` of this process (CapEff in /proc/self/status).
bool has_capability(int bit) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("CapEff:", 0) == 0) {
      unsigned long long caps = 0;
      std::istringstream(line.substr(7)) >> std::hex >> caps;
      return (caps >> bit) & 1ULL;
    }
  return false;
}

std::string limit_text(rlim_t v, const char* unit, rlim_t scale) {
  if (v == RLIM_INFINITY) return "unlimited";
  return std::to_string(v / scale) + unit;
}

constexpr int kCapIpcLock = 14, kCapSysNice = 23;

SystemFact kernel_fact() {
  SystemFact f{"kernel", "", false, ""};
  utsname u{};
  uname(&u);
  const std::string version = u.version;
  const bool rt = version.find("PREEMPT_RT") != std::string::npos || first_line("/sys/kernel/realtime") == "1";
  f.value = std::string(u.release) + " " + version + (rt ? ": PREEMPT_RT" : ": not PREEMPT_RT");
  f.ok = rt;
  if (!rt)
    f.change = "boot a PREEMPT_RT kernel (Debian: apt-get install linux-image-rt-amd64); a stock kernel's "
               "worst case is milliseconds";
  return f;
}

SystemFact governor_fact() {
  SystemFact f{"governor", "", false, ""};
  std::map<std::string, std::string> cpus;  // governor -> "0,1"
  for (int cpu = 0; cpu < 4096; ++cpu) {
    const std::string base = "/sys/devices/system/cpu/cpu" + std::to_string(cpu);
    std::error_code ec;
    if (!std::filesystem::is_directory(base, ec)) break;
    const std::string g = first_line(base + "/cpufreq/scaling_governor");
    if (g.empty()) continue;
    std::string& list = cpus[g];
    if (!list.empty()) list += ',';
    list += std::to_string(cpu);
  }
  if (cpus.empty()) {
    f.value = "not exposed (no cpufreq in /sys: a virtual machine, or the firmware sets the clock)";
    f.change = "on the controller PC: the 'performance' governor (cpupower frequency-set -g performance, package "
               "linux-cpupower) and deep C-states off in the BIOS";
    return f;
  }
  f.ok = cpus.size() == 1 && cpus.begin()->first == "performance";
  for (const auto& [g, list] : cpus) {
    if (!f.value.empty()) f.value += "; ";
    f.value += g;
    f.value += " (CPU ";
    f.value += list;
    f.value += ")";
  }
  if (!f.ok) f.change = "cpupower frequency-set -g performance (package linux-cpupower): a clock that ramps adds latency";
  return f;
}

SystemFact isolation_fact() {
  SystemFact f{"isolated CPUs", "", false, ""};
  const std::string iso = first_line("/sys/devices/system/cpu/isolated");
  const std::string nohz = first_line("/sys/devices/system/cpu/nohz_full");
  f.ok = !iso.empty();
  f.value = iso.empty() ? "none" : iso;
  if (!nohz.empty() && nohz != "(null)") f.value += ", nohz_full " + nohz;
  if (!f.ok)
    f.change = "isolcpus=N nohz_full=N rcu_nocbs=N on the kernel command line (one core for the controller), then "
               "taskset -c N lindelta_ctrl run ...";
  return f;
}

SystemFact rtprio_fact(int priority) {
  SystemFact f{"rtprio", "", false, ""};
  rlimit r{};
  getrlimit(RLIMIT_RTPRIO, &r);
  const bool cap = has_capability(kCapSysNice);
  f.value = "limit " + limit_text(r.rlim_cur, "", 1) + " (hard " + limit_text(r.rlim_max, "", 1) + ")" +
            (cap ? ", CAP_SYS_NICE held" : ", no CAP_SYS_NICE");
  f.ok = cap || (r.rlim_cur != RLIM_INFINITY ? r.rlim_cur >= static_cast<rlim_t>(priority) : true);
  f.value += f.ok ? ": SCHED_FIFO " + std::to_string(priority) + " permitted" : ": SCHED_FIFO " + std::to_string(priority) + " refused";
  if (!f.ok)
    f.change = "'USER - rtprio 95' in /etc/security/limits.conf (log in again), or setcap cap_sys_nice+ep on lindelta_ctrl";
  return f;
}

SystemFact memlock_fact() {
  SystemFact f{"memlock", "", false, ""};
  rlimit r{};
  getrlimit(RLIMIT_MEMLOCK, &r);
  const bool cap = has_capability(kCapIpcLock);
  f.value = "limit " + limit_text(r.rlim_cur, " kB", 1024) + " (hard " + limit_text(r.rlim_max, " kB", 1024) + ")" +
            (cap ? ", CAP_IPC_LOCK held" : ", no CAP_IPC_LOCK");
  f.ok = cap || r.rlim_cur == RLIM_INFINITY;
  f.value += f.ok ? ": mlockall permitted" : ": mlockall of the whole process will fail";
  if (!f.ok)
    f.change = "'USER - memlock unlimited' in /etc/security/limits.conf (log in again), or setcap cap_ipc_lock+ep on lindelta_ctrl";
  return f;
}

}  // namespace

std::vector<SystemFact> system_facts(int priority) {
  return {kernel_fact(), governor_fact(), isolation_fact(), rtprio_fact(priority), memlock_fact()};
}

}  // namespace lindelta::rt
