// Adam (Kingma & Ba) over a fixed list of parameters; its moments are part of a checkpoint.
#pragma once

#include <vector>

#include "nn/layers.hpp"

namespace robogan::nn {

struct AdamConfig {
  double lr = 1e-4;
  double beta1 = 0.5;  // BGAN's reference setting (trainer/gan/METHOD.md)
  double beta2 = 0.999;
  double eps = 1e-8;
};

class Adam {
 public:
  Adam(std::vector<Param*> params, AdamConfig config);
  void step();  // applies the accumulated gradients, then zeroes them
  const std::vector<Param*>& params() const { return params_; }

  AdamConfig config;
  long long t = 0;
  std::vector<Mat> m, v;

 private:
  std::vector<Param*> params_;
};

}  // namespace robogan::nn
