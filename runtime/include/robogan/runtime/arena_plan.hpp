// Where each buffer of a Sampler lives in its arena. One function lays it out, so the size a
// Model reports and the offsets the Sampler uses cannot disagree.
#pragma once

#include <cstddef>

namespace robogan::runtime {

class Model;

// Counting states of the constrained dynamic programme: counts 0..5 of each of the three
// limitable types (a limit of 6 is no limit and is not tracked).
inline constexpr int kMaxLimitStates = 6 * 6 * 6;

struct ArenaPlan {
  // Kept across queries (byte offsets from the arena base, each 16-byte aligned).
  std::size_t feature = 0;      // float[feature_dim]: terrain feature t
  std::size_t first_base = 0;   // float[mlp[0].out]: W_t t + b of the first generator layer
  std::size_t query_base = 0;   // float[mlp[0].out]: first_base + W_c c for the query's limits
  std::size_t latent = 0;       // float[latent_dim][K]
  std::size_t probs = 0;        // float[K][24]
  std::size_t log_probs = 0;    // float[K][24]
  std::size_t chosen = 0;       // uint16[K]: design index chosen per sample
  std::size_t drawn = 0;        // uint16[K]: design index drawn per sample
  std::size_t candidates = 0;   // uint16[2K]
  std::size_t mass = 0;         // double[2K]
  std::size_t seen = 0;         // uint64[64]: 4096-bit set of candidate designs
  std::size_t dp_max = 0;       // double[7][kMaxLimitStates]
  std::size_t dp_sum = 0;       // double[7][kMaxLimitStates]
  std::size_t dp_uniform = 0;   // double[7][kMaxLimitStates]
  // The performance head's (sizes 0 without one): H = its hidden width.
  std::size_t head_feature = 0;  // float[head feature]: its terrain feature h
  std::size_t head_base = 0;     // float[H]: W_h h + b of its hidden layer
  std::size_t head_ports = 0;    // float[24][H]: the hidden layer's design columns, by (port, type)
  std::size_t head_partial = 0;  // float[7][H]: the enumeration's sums after 0..6 ports
  std::size_t head_scores = 0;   // float[4096]: ranking scores of the designs kept
  // Scratch, shared: the encoder's buffers while encoding, the generator's while querying.
  std::size_t ping = 0, pong = 0, columns = 0;  // encoder: activations and im2col
  std::size_t act_a = 0, act_b = 0;             // generator: float[width][K]
  std::size_t total_bytes = 0;
};

ArenaPlan plan_arena(const Model& model, int max_samples);

}  // namespace robogan::runtime
