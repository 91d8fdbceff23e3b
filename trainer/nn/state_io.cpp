#include "nn/state_io.hpp"

namespace robogan::nn {

void write_params(ByteWriter& w, const std::vector<Param*>& params) {
  for (const Param* p : params) w.mat(p->value);
}

void read_params(ByteReader& r, const std::vector<Param*>& params) {
  for (Param* p : params) r.mat_into(p->value, p->name);
}

void write_norm_stats(ByteWriter& w, const std::vector<BatchNorm*>& norms) {
  for (const BatchNorm* b : norms) {
    w.mat(b->running_mean);
    w.mat(b->running_var);
  }
}

void read_norm_stats(ByteReader& r, const std::vector<BatchNorm*>& norms) {
  for (BatchNorm* b : norms) {
    Mat mean = b->running_mean, var = b->running_var;
    r.mat_into(mean, "batch-norm running mean");
    r.mat_into(var, "batch-norm running variance");
    b->running_mean = mean.col(0);
    b->running_var = var.col(0);
  }
}

void write_adam(ByteWriter& w, const Adam& a) {
  w.i64(a.t);
  for (std::size_t i = 0; i < a.m.size(); ++i) {
    w.mat(a.m[i]);
    w.mat(a.v[i]);
  }
}

void read_adam(ByteReader& r, Adam& a) {
  a.t = r.i64();
  for (std::size_t i = 0; i < a.m.size(); ++i) {
    r.mat_into(a.m[i], "optimiser moment of " + a.params()[i]->name);
    r.mat_into(a.v[i], "optimiser moment of " + a.params()[i]->name);
  }
}

}  // namespace robogan::nn
