// JSON text for the terminals' --json output and the files they write.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace robogan::cli {

// A byte that is not UTF-8 becomes U+FFFD: a Linux file name is any bytes, and nlohmann::json's
// dump() would otherwise throw after the work is done (and before an --out file is written).
inline std::string json_text(const nlohmann::json& j, int indent = -1) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace robogan::cli
