// Terrain files (JSON). Example:
//   { "format": "robogan-terrain", "version": 1,
//     "params": { "seed": 7, "max_height_m": 0.08, "min_spacing_m": 0.7,
//                 "block_side_min_m": 0.1, "block_side_max_m": 1.0, "flat": false },
//     "blocks": [ { "x_m": 2.0, "y_m": 0.5, "size_x_m": 0.4, "size_y_m": 0.3, "height_m": 0.05 } ],
//     "height_grid": { "cells_x": 50, "cells_y": 20, "heights_m": [ ...1000 numbers, x fastest... ] } }
// "params" is a record of how the blocks were made; "blocks" and the optional "height_grid"
// (a user's own map in the HeightMapGeometry of terrain.hpp) are what the robot meets: a grid
// becomes one block per non-zero cell, added to the listed blocks.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "robogan/terrain.hpp"

namespace robogan {

// A terrain file of kMaxTerrainBlocks blocks written by terrain_to_json is about 4 MB: larger
// files are refused before they are read (a field computer has little memory to parse in).
inline constexpr std::uintmax_t kMaxTerrainFileBytes = std::uintmax_t{8} << 20;

// Parses and validates; on failure returns nullopt and a one-line message in *error.
std::optional<Terrain> parse_terrain_json(const std::string& text, std::string* error);
std::optional<Terrain> load_terrain_file(const std::string& path, std::string* error);

// Numbers are written with round-trip precision, so load(save(t)) == t bit for bit.
std::string terrain_to_json(const Terrain& t);

}  // namespace robogan
