#include "robogan/terrain_file.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "robogan/atomic_file.hpp"
#include "robogan/json_parse.hpp"

namespace robogan {

using nlohmann::json;

namespace {

// Reads a number field, failing with the field's name on a missing or non-numeric value.
bool get_number(const json& obj, const char* key, double* out, std::string* err, const std::string& where) {
  const auto it = obj.find(key);
  if (it == obj.end() || !it->is_number()) {
    *err = where + "\"" + key + "\" must be a number";
    return false;
  }
  *out = it->get<double>();
  if (!std::isfinite(*out)) {
    *err = where + "\"" + key + "\" is not finite";
    return false;
  }
  return true;
}

bool parse_params(const json& j, TerrainParams* p, std::string* err) {
  if (!j.is_object()) { *err = "\"params\" must be an object"; return false; }
  const std::string w = "params: ";
  if (j.contains("seed")) {
    if (!j["seed"].is_number_unsigned()) { *err = w + "\"seed\" must be a non-negative integer"; return false; }
    p->seed = j["seed"].get<std::uint64_t>();
  }
  for (auto [key, field] : {std::pair{"max_height_m", &p->max_height_m}, {"min_height_fraction", &p->min_height_fraction},
                            {"min_spacing_m", &p->min_spacing_m},
                            {"block_side_min_m", &p->block_side_min_m}, {"block_side_max_m", &p->block_side_max_m}}) {
    if (j.contains(key) && !get_number(j, key, field, err, w)) return false;
  }
  if (j.contains("flat")) {
    if (!j["flat"].is_boolean()) { *err = w + "\"flat\" must be true or false"; return false; }
    p->flat = j["flat"].get<bool>();
  }
  // They only record how the blocks were made, but tools read them (the highest block): keep them sane.
  if (p->max_height_m < 0 || p->max_height_m > 2.0) { *err = w + "\"max_height_m\" must be in [0, 2] m"; return false; }
  if (p->min_height_fraction < 0 || p->min_height_fraction > 1) { *err = w + "\"min_height_fraction\" must be in [0, 1]"; return false; }
  if (p->min_spacing_m < 0) { *err = w + "\"min_spacing_m\" must not be negative"; return false; }
  if (p->block_side_min_m < 0 || p->block_side_max_m < p->block_side_min_m) {
    *err = w + "block sides must satisfy 0 <= \"block_side_min_m\" <= \"block_side_max_m\"";
    return false;
  }
  return true;
}

bool parse_grid(const json& g, std::vector<Block>* blocks, std::string* err) {
  if (!g.is_object()) { *err = "\"height_grid\" must be an object"; return false; }
  double cx = 0, cy = 0;
  if (!get_number(g, "cells_x", &cx, err, "height_grid: ") || !get_number(g, "cells_y", &cy, err, "height_grid: ")) return false;
  if (cx != kMapCellsX || cy != kMapCellsY) {
    *err = "height_grid: expected 50 x 20 cells over x [-1, 9] m, y [-2, 2] m, got " + g["cells_x"].dump() + " x " +
           g["cells_y"].dump();
    return false;
  }
  const auto it = g.find("heights_m");
  if (it == g.end() || !it->is_array() || it->size() != static_cast<std::size_t>(kMapCells)) {
    *err = "height_grid: \"heights_m\" must be an array of 1000 numbers";
    return false;
  }
  HeightMap map{};
  for (std::size_t i = 0; i < map.size(); ++i) {
    const json& v = (*it)[i];
    if (!v.is_number()) { *err = "height_grid: heights_m[" + std::to_string(i) + "] is not a number"; return false; }
    const double h = v.get<double>();
    if (!std::isfinite(h) || h < 0.0 || h > 2.0) {
      *err = "height_grid: heights_m[" + std::to_string(i) + "] must be finite and in [0, 2] m";
      return false;
    }
    map[i] = static_cast<float>(h);
  }
  const auto extra = blocks_from_height_map(map);
  blocks->insert(blocks->end(), extra.begin(), extra.end());
  return true;
}

}  // namespace

std::optional<Terrain> parse_terrain_json(const std::string& text, std::string* error) {
  std::string err;
  json j;
  try {
    j = parse_json_unique_keys(text);
  } catch (const RepeatedJsonKey& e) {
    err = e.what();
  } catch (const json::parse_error& e) {
    err = "not valid JSON (at byte " + std::to_string(e.byte) + ")";
  } catch (const json::exception&) {
    err = "not valid JSON (a number out of range)";
  }
  if (!err.empty()) {
    if (error) *error = err;
    return std::nullopt;
  }
  if (!j.is_object()) err = "top level must be an object";
  else if (!j.contains("format") || !j["format"].is_string() || j["format"].get<std::string>() != "robogan-terrain")
    err = "\"format\" must be \"robogan-terrain\"";
  else if (!j.contains("version"))
    err = "no \"version\" (a terrain file from `robogan-train terrain` has \"version\": 1)";
  else if (!j["version"].is_number_integer() || j["version"].get<std::int64_t>() != 1)
    err = "unsupported \"version\" " + j["version"].dump() + " (this build reads version 1)";
  else if (j.contains("terrain_version") &&
           (!j["terrain_version"].is_number_integer() || j["terrain_version"].get<std::int64_t>() < 1 ||
            j["terrain_version"].get<std::int64_t>() > kTerrainVersion))
    err = "\"terrain_version\" " + j["terrain_version"].dump() + " is not a terrain version this build knows (1-" +
          std::to_string(kTerrainVersion) + ")";
  Terrain t;
  if (err.empty() && j.contains("params")) parse_params(j["params"], &t.params, &err);
  if (err.empty() && !j.contains("blocks") && !j.contains("height_grid")) err = "needs \"blocks\" or \"height_grid\"";
  if (err.empty() && j.contains("blocks")) {
    const json& bl = j["blocks"];
    if (!bl.is_array()) err = "\"blocks\" must be an array";
    for (std::size_t i = 0; err.empty() && i < bl.size(); ++i) {
      const std::string where = "blocks[" + std::to_string(i) + "]: ";
      if (!bl[i].is_object()) { err = where + "must be an object"; break; }
      Block b;
      if (get_number(bl[i], "x_m", &b.x_m, &err, where) && get_number(bl[i], "y_m", &b.y_m, &err, where) &&
          get_number(bl[i], "size_x_m", &b.size_x_m, &err, where) &&
          get_number(bl[i], "size_y_m", &b.size_y_m, &err, where) &&
          get_number(bl[i], "height_m", &b.height_m, &err, where))
        t.blocks.push_back(b);
    }
  }
  if (err.empty() && j.contains("height_grid")) parse_grid(j["height_grid"], &t.blocks, &err);
  if (err.empty()) err = validate_terrain(t);
  if (!err.empty()) {
    if (error) *error = err;
    return std::nullopt;
  }
  return t;
}

std::optional<Terrain> load_terrain_file(const std::string& path, std::string* error) {
  std::string read_err;
  const auto text = read_file(path, &read_err, kMaxTerrainFileBytes);
  if (!text) {
    if (error) *error = "terrain file " + read_err;
    return std::nullopt;
  }
  std::string err;
  auto t = parse_terrain_json(*text, &err);
  if (!t && error) *error = "terrain file " + path + ": " + err;
  return t;
}

std::string terrain_to_json(const Terrain& t) {
  json j;
  j["format"] = "robogan-terrain";
  j["version"] = 1;
  j["terrain_version"] = kTerrainVersion;  // the distribution that --seed draws from
  const TerrainParams& p = t.params;
  j["params"] = {{"seed", p.seed}, {"max_height_m", p.max_height_m}, {"min_height_fraction", p.min_height_fraction},
                 {"min_spacing_m", p.min_spacing_m},
                 {"block_side_min_m", p.block_side_min_m}, {"block_side_max_m", p.block_side_max_m}, {"flat", p.flat}};
  json blocks = json::array();
  for (const Block& b : t.blocks) {
    blocks.push_back({{"x_m", b.x_m}, {"y_m", b.y_m}, {"size_x_m", b.size_x_m}, {"size_y_m", b.size_y_m},
                      {"height_m", b.height_m}});
  }
  j["blocks"] = std::move(blocks);
  return j.dump(1) + "\n";
}

}  // namespace robogan
