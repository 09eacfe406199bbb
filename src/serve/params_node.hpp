// What a Params holds: an object inside a parsed document it shares.
#pragma once
#include <memory>

#include <nlohmann/json.hpp>

#include "lindelta/serve/params.hpp"

namespace lindelta::serve {

using Json = nlohmann::json;

struct Params::Node {
  std::shared_ptr<const Json> root;  // owns the document
  const Json* value;                 // this object inside it
};

}  // namespace lindelta::serve
