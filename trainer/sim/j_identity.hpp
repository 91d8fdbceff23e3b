// The identity of a J: everything that decides the number a design scores on a terrain besides
// the design and the terrain's blocks. Tables, checkpoints and model files record it, so that a
// J of one simulator is never compared with, or mixed into, a J of another.
#pragma once

#include <string>

#include "simulation.hpp"

namespace robogan::sim {

// Episodes averaged per J under the --episodes convention (1, 2, 4 or 8).
int episodes_of(const SimConfig& c);

// One line, e.g. "terrain 2, robot 2, tripod 2, 2 episodes x 20 s, dt 0.02 s, exact": the
// terrain distribution, robot-model and controller versions, and the settings of SimConfig.
std::string j_identity(const SimConfig& c);

// Whether the J an identity names averages the mirror pair, so that J(design, terrain) equals
// J of the mirror images: every J of 2 or more episodes; a 1-episode J sees one side only.
bool mirror_symmetric(const std::string& identity);

}  // namespace robogan::sim
