#include "nn/layers.hpp"

#include <cmath>

namespace robogan::nn {
namespace {
void fill_normal(Mat& m, double stddev, Rng& rng) {
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i) m(i, j) = stddev * rng.normal();
}
}  // namespace

void zero_grad(const std::vector<Param*>& params) {
  for (Param* p : params) p->grad.setZero();
}

// ---- Dense ----
Dense::Dense(std::string name, int in_features, int out_features, Rng& rng) {
  w.init(name + ".w", out_features, in_features);
  b.init(name + ".b", out_features, 1);
  fill_normal(w.value, std::sqrt(2.0 / in_features), rng);
}

Mat Dense::forward(const Mat& x) {
  x_ = x;
  return (w.value * x).colwise() + b.value.col(0);
}

Mat Dense::backward(const Mat& dy) {
  w.grad.noalias() += dy * x_.transpose();
  b.grad.col(0) += dy.rowwise().sum();
  return w.value.transpose() * dy;
}

// ---- Conv2d ----
Conv2d::Conv2d(std::string name, MapShape in, int out_channels, int kernel, int stride, Rng& rng)
    : in_(in), k_(kernel), stride_(stride) {
  const int pad = k_ / 2;
  out_.channels = out_channels;
  out_.height = (in.height + 2 * pad - k_) / stride_ + 1;
  out_.width = (in.width + 2 * pad - k_) / stride_ + 1;
  w.init(name + ".w", out_channels, in.channels * k_ * k_);
  b.init(name + ".b", out_channels, 1);
  fill_normal(w.value, std::sqrt(2.0 / (in.channels * k_ * k_)), rng);
}

template <typename F>
void Conv2d::for_each_tap(F&& f) const {
  const int pad = k_ / 2;
  for (int c = 0; c < in_.channels; ++c)
    for (int ky = 0; ky < k_; ++ky)
      for (int kx = 0; kx < k_; ++kx) {
        const int row = (c * k_ + ky) * k_ + kx;
        for (int oy = 0; oy < out_.height; ++oy) {
          const int iy = oy * stride_ - pad + ky;
          if (iy < 0 || iy >= in_.height) continue;
          for (int ox = 0; ox < out_.width; ++ox) {
            const int ix = ox * stride_ - pad + kx;
            if (ix < 0 || ix >= in_.width) continue;
            f(row, oy * out_.width + ox, (c * in_.height + iy) * in_.width + ix);
          }
        }
      }
}

Mat Conv2d::im2col(const double* map) const {
  Mat cols = Mat::Zero(in_.channels * k_ * k_, out_.height * out_.width);
  for_each_tap([&](int row, int col, int at) { cols(row, col) = map[at]; });
  return cols;
}

using RowMajorMap = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;
using ConstRowMajorMap = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;

Mat Conv2d::forward(const Mat& x) {
  const Eigen::Index n = x.cols();
  const int hw = out_.height * out_.width;
  Mat y(out_.size(), n);
  cols_.resize(static_cast<std::size_t>(n));
  for (Eigen::Index s = 0; s < n; ++s) {
    Mat& cols = cols_[static_cast<std::size_t>(s)];
    cols = im2col(x.col(s).data());
    // The output column in [c][y][x] order is the row-major (channels x hw) product.
    RowMajorMap(y.col(s).data(), out_.channels, hw) = (w.value * cols).colwise() + b.value.col(0);
  }
  return y;
}

Mat Conv2d::backward(const Mat& dy) {
  const Eigen::Index n = dy.cols();
  const int hw = out_.height * out_.width;
  Mat dx = Mat::Zero(in_.size(), n);
  for (Eigen::Index s = 0; s < n; ++s) {
    const Mat g = ConstRowMajorMap(dy.col(s).data(), out_.channels, hw);
    w.grad.noalias() += g * cols_[static_cast<std::size_t>(s)].transpose();
    b.grad.col(0) += g.rowwise().sum();
    const Mat dcols = w.value.transpose() * g;
    double* dmap = dx.col(s).data();
    for_each_tap([&](int row, int col, int at) { dmap[at] += dcols(row, col); });
  }
  return dx;
}

// ---- BatchNorm ----
BatchNorm::BatchNorm(std::string name, int features, double momentum_in, double eps_in)
    : momentum(momentum_in), eps(eps_in) {
  gamma.init(name + ".gamma", features, 1);
  beta.init(name + ".beta", features, 1);
  gamma.value.setOnes();
  running_mean = Vec::Zero(features);
  running_var = Vec::Ones(features);
}

Mat BatchNorm::forward(const Mat& x, bool training) {
  if (!training) {
    inv_std_ = (running_var.array() + eps).rsqrt();
    xhat_ = (x.colwise() - running_mean).array().colwise() * inv_std_.array();
    training_ = false;
    return (xhat_.array().colwise() * gamma.value.col(0).array()).matrix().colwise() + beta.value.col(0);
  }
  training_ = true;
  const double n = static_cast<double>(x.cols());
  const Vec mean = x.rowwise().mean();
  const Mat centred = x.colwise() - mean;
  const Vec var = centred.array().square().rowwise().sum() / n;  // biased, as used for normalising
  inv_std_ = (var.array() + eps).rsqrt();
  xhat_ = centred.array().colwise() * inv_std_.array();
  running_mean = (1.0 - momentum) * running_mean + momentum * mean;
  const double unbiased = n > 1 ? n / (n - 1) : 1.0;
  running_var = (1.0 - momentum) * running_var + momentum * unbiased * var;
  return (xhat_.array().colwise() * gamma.value.col(0).array()).matrix().colwise() + beta.value.col(0);
}

Mat BatchNorm::backward(const Mat& dy) {
  const double n = static_cast<double>(dy.cols());
  gamma.grad.col(0) += (dy.array() * xhat_.array()).rowwise().sum().matrix();
  beta.grad.col(0) += dy.rowwise().sum();
  const Mat dxhat = dy.array().colwise() * gamma.value.col(0).array();
  if (!training_) return dxhat.array().colwise() * inv_std_.array();  // the statistics are constants
  const Vec mean_dxhat = dxhat.rowwise().mean();
  const Vec mean_dxhat_xhat = (dxhat.array() * xhat_.array()).rowwise().sum().matrix() / n;
  Mat dx = dxhat.colwise() - mean_dxhat;
  dx -= (xhat_.array().colwise() * mean_dxhat_xhat.array()).matrix();
  return dx.array().colwise() * inv_std_.array();
}

// ---- Relu ----
Mat Relu::forward(const Mat& x) {
  mask_ = (x.array() > 0.0).cast<double>();
  return x.cwiseProduct(mask_);
}

Mat Relu::backward(const Mat& dy) const { return dy.cwiseProduct(mask_); }

}  // namespace robogan::nn
