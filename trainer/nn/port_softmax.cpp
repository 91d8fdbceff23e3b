#include "nn/port_softmax.hpp"

#include <cmath>

namespace robogan::nn {

Mat port_softmax(const Mat& logits) {
  Mat p(logits.rows(), logits.cols());
  for (Eigen::Index s = 0; s < logits.cols(); ++s)
    for (int port = 0; port < kPortCount; ++port) {
      const auto in = logits.col(s).segment(port * kModuleTypeCount, kModuleTypeCount);
      const Vec e = (in.array() - in.maxCoeff()).exp();
      p.col(s).segment(port * kModuleTypeCount, kModuleTypeCount) = e / e.sum();
    }
  return p;
}

double log_prob(const Mat& logits, Eigen::Index column, const Design& d) {
  double lp = 0.0;
  for (int port = 0; port < kPortCount; ++port) {
    const auto in = logits.col(column).segment(port * kModuleTypeCount, kModuleTypeCount);
    const double mx = in.maxCoeff();
    const double lse = mx + std::log((in.array() - mx).exp().sum());
    lp += in(static_cast<int>(d.ports[static_cast<std::size_t>(port)])) - lse;
  }
  return lp;
}

Design sample_design(const Mat& probs, Eigen::Index column, Rng& rng) {
  Design d;
  for (int port = 0; port < kPortCount; ++port) {
    double u = rng.uniform();
    int type = kModuleTypeCount - 1;
    for (int k = 0; k < kModuleTypeCount; ++k) {
      u -= probs(port * kModuleTypeCount + k, column);
      if (u < 0.0) { type = k; break; }
    }
    d.ports[static_cast<std::size_t>(port)] = static_cast<Module>(type);
  }
  return d;
}

void one_hot(const Design& d, Eigen::Ref<Vec> out) {
  out.setZero();
  for (int port = 0; port < kPortCount; ++port)
    out(port * kModuleTypeCount + static_cast<int>(d.ports[static_cast<std::size_t>(port)])) = 1.0;
}

}  // namespace robogan::nn
