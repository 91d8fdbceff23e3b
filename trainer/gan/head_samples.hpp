// The performance head's training data (README, Emergency answers): J of random designs on many
// training terrains (seeds with bit 63 set, as the generator's), in chunk files of a directory that
// `robogan-train head-data` fills and `head-train` reads. A chunk file is CSV:
//
//   # j: <J identity>
//   # head samples: seed S, chunk C, terrains T, designs D
//   terrain_seed,design,j_m
//   9223372036854775817,wnwbwl,3.142
//
// Chunks are independent and written atomically, so an interrupted run resumes at the first
// missing chunk and the directory never holds half a chunk.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "robogan/design.hpp"
#include "robogan/random.hpp"

namespace robogan::gan {

struct HeadSample {
  std::uint64_t terrain_seed = 0;
  Design design;
  double j_m = 0.0;
};

struct HeadChunkSpec {
  std::uint64_t seed = 1;        // of the data set: terrains and designs follow from it
  int chunk = 0;
  int terrains = 8;              // per chunk
  int designs_per_terrain = 128;
};

// Chunks of one data set (one head-data run): the same seed, terrains per chunk and designs per
// terrain; "--seed 1 --chunk-terrains 8 --designs-per-terrain 128", for messages.
bool same_data_set(const HeadChunkSpec& a, const HeadChunkSpec& b);
std::string spec_text(const HeadChunkSpec& s);

// The training-terrain seed of terrain k of chunk c (bit 63 set: never a test terrain).
std::uint64_t head_terrain_seed(std::uint64_t seed, int chunk, int k);

// A design for the data set: half of them uniform over all 4096 (empty ports included), half
// mostly one type (each port that type with a probability drawn from U(0.5, 1), else uniform),
// so that pure families, where optima lie, are as well covered as mixtures.
Design draw_sample_design(Rng& rng);

// The chunk's (terrain, design) pairs, terrain by terrain: a pure function of the spec.
std::vector<HeadSample> chunk_jobs(const HeadChunkSpec& spec);

std::string chunk_file_name(int chunk);  // head-samples-00042.csv
std::string chunk_csv(const HeadChunkSpec& spec, const std::string& j_identity, const std::vector<HeadSample>& rows);

struct HeadChunk {
  std::string j_identity;
  HeadChunkSpec spec;
  std::vector<HeadSample> rows;
};
// Parses a chunk file; std::runtime_error naming `source` and the line on anything malformed.
HeadChunk parse_chunk_csv(const std::string& text, const std::string& source);

}  // namespace robogan::gan
