#include "nn/adam.hpp"

#include <cmath>

namespace robogan::nn {

Adam::Adam(std::vector<Param*> params, AdamConfig c) : config(c), params_(std::move(params)) {
  for (Param* p : params_) {
    m.push_back(Mat::Zero(p->value.rows(), p->value.cols()));
    v.push_back(Mat::Zero(p->value.rows(), p->value.cols()));
  }
}

void Adam::step() {
  ++t;
  const double bc1 = 1.0 - std::pow(config.beta1, static_cast<double>(t));
  const double bc2 = 1.0 - std::pow(config.beta2, static_cast<double>(t));
  for (std::size_t i = 0; i < params_.size(); ++i) {
    Param& p = *params_[i];
    m[i] = config.beta1 * m[i] + (1.0 - config.beta1) * p.grad;
    v[i] = config.beta2 * v[i] + (1.0 - config.beta2) * p.grad.cwiseProduct(p.grad);
    p.value.array() -= config.lr * (m[i].array() / bc1) / ((v[i].array() / bc2).sqrt() + config.eps);
    p.grad.setZero();
  }
}

}  // namespace robogan::nn
