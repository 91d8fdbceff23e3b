#include "gan/bgan_loss.hpp"

#include <cmath>

#include "nn/port_softmax.hpp"

namespace robogan::gan {
namespace {
// log(1 + e^x) without overflow.
double softplus(double x) { return x > 0 ? x + std::log1p(std::exp(-x)) : std::log1p(std::exp(x)); }
double sigmoid(double x) { return x >= 0 ? 1.0 / (1.0 + std::exp(-x)) : std::exp(x) / (1.0 + std::exp(x)); }
}  // namespace

BganGeneratorLoss bgan_generator_loss(const nn::Mat& logits, std::span<const Design> samples,
                                      std::span<const double> d_logits, int m_count) {
  const Eigen::Index n = logits.cols();
  const std::size_t m_size = static_cast<std::size_t>(m_count);
  BganGeneratorLoss out;
  out.dlogits = nn::Mat::Zero(logits.rows(), n);
  const nn::Mat probs = nn::port_softmax(logits);
  std::vector<double> w(m_size);
  nn::Vec hot(nn::kLogits);
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::size_t base = static_cast<std::size_t>(i) * m_size;
    double mx = d_logits[base];
    for (std::size_t m = 1; m < m_size; ++m) mx = std::max(mx, d_logits[base + m]);
    double sum = 0.0;
    for (std::size_t m = 0; m < m_size; ++m) sum += (w[m] = std::exp(d_logits[base + m] - mx));
    double sq = 0.0;
    for (std::size_t m = 0; m < m_size; ++m) {
      w[m] /= sum;
      sq += w[m] * w[m];
      out.loss -= w[m] * nn::log_prob(logits, i, samples[base + m]);
      // d(-w log P)/dlogits = -w (onehot - probs); summed over m with sum w = 1.
      nn::one_hot(samples[base + m], hot);
      out.dlogits.col(i) -= w[m] * hot;
    }
    out.dlogits.col(i) += probs.col(i);
    out.mean_ess += 1.0 / sq;
  }
  out.loss /= static_cast<double>(n);
  out.dlogits /= static_cast<double>(n);
  out.mean_ess /= static_cast<double>(n);
  return out;
}

BceLoss discriminator_bce(const nn::Mat& real, const nn::Mat& fake) {
  BceLoss out;
  out.dreal.resize(1, real.cols());
  out.dfake.resize(1, fake.cols());
  const double nr = static_cast<double>(real.cols()), nf = static_cast<double>(fake.cols());
  for (Eigen::Index i = 0; i < real.cols(); ++i) {
    out.loss += softplus(-real(0, i)) / nr;           // -log sigmoid(l)
    out.dreal(0, i) = (sigmoid(real(0, i)) - 1.0) / nr;
  }
  for (Eigen::Index i = 0; i < fake.cols(); ++i) {
    out.loss += softplus(fake(0, i)) / nf;            // -log(1 - sigmoid(l))
    out.dfake(0, i) = sigmoid(fake(0, i)) / nf;
  }
  return out;
}

}  // namespace robogan::gan
