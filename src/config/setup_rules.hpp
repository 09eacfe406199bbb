// The checks of a setup that relate keys of several sections: combinations
// that make a confirmed stop impossible (the standstill window against its
// timeout, the heartbeat timeout against the cycle, supervision times shorter
// than a cycle), an encoder too coarse for the control, a bus that cannot
// carry the cycle, friction the motors cannot overcome. Each is a ConfigError
// at the line of the key most likely at fault, naming the other keys with
// their lines. docs/configuration.md lists every rule with its reason.
#pragma once
#include "lindelta/config/controller_config.hpp"
#include "lindelta/model/robot.hpp"
#include "yaml_reader.hpp"

namespace lindelta::config_detail {

// `top` is the file's top-level mapping, already read into `cfg` and `robot`.
void check_setup_rules(const Map& top, const ControllerConfig& cfg, const Robot& robot);

// Seconds from a stop command at slider speed v0 (a ramp at `decel` m/s², or
// at once if 0) until the controller's speed estimate (the run's α-β-γ
// tracker at `rate`) has been below `threshold` for `cycles` consecutive
// cycles; +inf if that takes longer than `limit` s.
double standstill_confirm_time(double rate, double v0, double decel, double threshold, int cycles, double limit);

// The largest speed estimate [m/s] a resting slider shows when its position
// steps by one encoder count of `count` metres (a drive holding position
// dithers by a count).
double one_count_speed(double rate, double count);

}  // namespace lindelta::config_detail
