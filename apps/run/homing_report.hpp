// The homing part of the lifecycle report (lifecycle_report.hpp), as text and JSON.
#pragma once
#include <string>

#include "lindelta/run/lifecycle_report.hpp"

namespace lindelta::run {

std::string format_homing(const HomingReport& h);  // "" if no homing was requested
std::string homing_json(const HomingReport& h);    // one JSON object ({"requested": false, ...} if none)

}  // namespace lindelta::run
