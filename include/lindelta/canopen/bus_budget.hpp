// The CAN bus budget of a PDO layout (docs/canopen.md): classic CAN, 11-bit ids,
// frame bits = 44 + 8n + 3 interframe, plus up to floor((34 + 8n - 1)/4)
// stuff bits. Pure arithmetic, usable at compile time. Counts the per-cycle
// frames only; the heartbeats (master and drives, 1-byte frames every 50 ms by
// default: 4 × 65 bits worst case × 20 Hz = 5.2 kbit/s) come on top.
#pragma once
#include <array>

namespace lindelta::canopen {

struct FrameBits {
  int nominal = 0;
  int worst = 0;  // with the maximum number of stuff bits
};
constexpr FrameBits frame_bits(int data_bytes) noexcept {
  const int n = data_bytes < 0 ? 0 : data_bytes > 8 ? 8 : data_bytes;
  const int nominal = 44 + 8 * n + 3;
  return {nominal, nominal + (34 + 8 * n - 1) / 4};
}

// Per drive: the byte length of each RPDO and TPDO sent every cycle (0 = unused).
struct PdoLayout {
  std::array<int, 4> rpdo_bytes{8, 0, 0, 0};
  std::array<int, 4> tpdo_bytes{8, 0, 0, 0};
  bool sync = true;  // one SYNC (0 bytes) per cycle
};

struct BusBudget {
  int frames = 0;             // per cycle
  int bits_nominal = 0;       // per cycle
  int bits_worst = 0;         // per cycle, worst-case stuffing
  double load_nominal = 0;    // fraction of the bit rate at the cycle rate
  double load_worst = 0;
  double min_cycle_nominal = 0;  // [s] shortest cycle the bits fit in
  double min_cycle_worst = 0;    // [s]
  bool fits() const noexcept { return load_worst <= 1.0; }
};

constexpr BusBudget bus_budget(const PdoLayout& layout, int drives, double cycle_rate_hz,
                               double bitrate) noexcept {
  BusBudget b;
  for (int i = 0; i < 4; ++i) {
    for (int len : {layout.rpdo_bytes[i], layout.tpdo_bytes[i]}) {
      if (len <= 0) continue;
      const FrameBits f = frame_bits(len);
      b.frames += drives;
      b.bits_nominal += drives * f.nominal;
      b.bits_worst += drives * f.worst;
    }
  }
  if (layout.sync) {
    const FrameBits s = frame_bits(0);
    b.frames += 1;
    b.bits_nominal += s.nominal;
    b.bits_worst += s.worst;
  }
  if (bitrate > 0) {
    b.load_nominal = b.bits_nominal * cycle_rate_hz / bitrate;
    b.load_worst = b.bits_worst * cycle_rate_hz / bitrate;
    b.min_cycle_nominal = b.bits_nominal / bitrate;
    b.min_cycle_worst = b.bits_worst / bitrate;
  }
  return b;
}

}  // namespace lindelta::canopen
