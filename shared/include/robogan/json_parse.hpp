// JSON the user writes (terrain files, training settings): nlohmann's parser keeps the last of
// two equal keys in an object without a word, so a setting given twice would silently mean the
// second. This parse refuses it instead.
#pragma once

#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace robogan {

struct RepeatedJsonKey : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// nlohmann::json::parse, throwing RepeatedJsonKey ("key \"k\" appears twice in one object")
// as well as its own exceptions.
inline nlohmann::json parse_json_unique_keys(const std::string& text) {
  using Event = nlohmann::json::parse_event_t;
  std::vector<std::set<std::string>> open;  // the keys of each object being read, innermost last
  return nlohmann::json::parse(text, [&](int, Event e, nlohmann::json& parsed) {
    if (e == Event::object_start) open.emplace_back();
    if (e == Event::object_end && !open.empty()) open.pop_back();
    if (e == Event::key && !open.empty() && !open.back().insert(parsed.get<std::string>()).second)
      throw RepeatedJsonKey("key \"" + parsed.get<std::string>() + "\" appears twice in one object");
    return true;
  });
}

}  // namespace robogan
