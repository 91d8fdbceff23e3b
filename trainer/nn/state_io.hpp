// Learnable state in and out of a checkpoint: parameter values, batch-norm running statistics
// and Adam's moments, in list order. Shapes are checked on the way in (ByteReader::mat_into).
#pragma once

#include <vector>

#include "nn/adam.hpp"
#include "nn/layers.hpp"
#include "nn/serialize.hpp"

namespace robogan::nn {

void write_params(ByteWriter& w, const std::vector<Param*>& params);
void read_params(ByteReader& r, const std::vector<Param*>& params);
void write_norm_stats(ByteWriter& w, const std::vector<BatchNorm*>& norms);
void read_norm_stats(ByteReader& r, const std::vector<BatchNorm*>& norms);
void write_adam(ByteWriter& w, const Adam& a);
void read_adam(ByteReader& r, Adam& a);

}  // namespace robogan::nn
