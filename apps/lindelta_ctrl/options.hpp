// Options every subcommand shares the checking of: a number is parsed strictly
// and range-checked before CLI11 converts it (lindelta/config/number_text.hpp),
// so `--dwell 1e18`, `--duration nan` or `--rate abc` end as one line naming
// the flag, with exit status 2. Use add_number() for every numeric flag.
#pragma once
#include <CLI/CLI.hpp>

#include <string>

#include "lindelta/config/number_text.hpp"

namespace lindelta_ctrl {

// The ranges lindelta_ctrl's flags use (name them here, not at each flag).
inline constexpr lindelta::NumberRange kPathDuration{0, 3600, true, false, "s"};   // a path, one hour at most
inline constexpr lindelta::NumberRange kHoldTime{0, 3600, false, false, "s"};      // a dwell or hold
inline constexpr lindelta::NumberRange kSampleRate{0, 1e6, true, false, "Hz"};     // plan samples
inline constexpr lindelta::NumberRange kPayload{0, 100, false, false, "kg"};       // what the platform carries
inline constexpr lindelta::NumberRange kFilterCutoff{0, 1e4, true, true, "Hz"};      // a low-pass cut-off
inline constexpr lindelta::NumberRange kCheckDuration{0.1, 3600, false, false, "s"};

// A CLI11 check (and canonical re-spelling) of a number in `r`.
CLI::Validator number_in(const lindelta::NumberRange& r);

// An empty word is never a value: `--out ""`, `--sim-fault ""` or `plot ""`
// is a usage error naming the flag (StatusError), not a default in disguise.
// Checks `app` and the subcommand given.
void reject_empty_values(const CLI::App& app);

// What was wrong with the command line, the first thing first: CLI11 checks
// required options before it reports a word it does not know, so `plan --bogus`
// would say "--out is required"; the unknown word is named instead.
std::string parse_problem(const CLI::App& app, const CLI::ParseError& e);

// --flag NUMBER checked against `r`; the help names the range.
template <typename T>
CLI::Option* add_number(CLI::App* sub, const std::string& flag, T& var, const std::string& help,
                        const lindelta::NumberRange& r) {
  return sub->add_option(flag, var, help + " (" + r.describe() + ")")->check(number_in(r));
}

}  // namespace lindelta_ctrl
