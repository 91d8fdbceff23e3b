// Neural-network layers on Eigen for the trainer. Activations are matrices of shape
// (features x batch): one column per sample. Every layer caches what its backward pass needs
// during forward, accumulates parameter gradients in backward (zero them with zero_grad), and
// returns the gradient with respect to its input. Double precision: the networks are small, the
// simulator dominates the cost, and finite-difference checks stay tight.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "robogan/random.hpp"

namespace robogan::nn {

using Mat = Eigen::MatrixXd;
using Vec = Eigen::VectorXd;

// A trainable tensor and its gradient, same shape.
struct Param {
  std::string name;
  Mat value;
  Mat grad;
  void init(std::string n, Eigen::Index rows, Eigen::Index cols) {
    name = std::move(n);
    value = Mat::Zero(rows, cols);
    grad = Mat::Zero(rows, cols);
  }
};

// y = W x + b.
class Dense {
 public:
  Dense() = default;
  // He-normal initialisation (std sqrt(2 / in)), zero bias.
  Dense(std::string name, int in_features, int out_features, Rng& rng);
  Mat forward(const Mat& x);
  Mat backward(const Mat& dy);
  std::vector<Param*> params() { return {&w, &b}; }

  Param w;  // out x in
  Param b;  // out x 1

 private:
  Mat x_;
};

struct MapShape {
  int channels = 1, height = 1, width = 1;
  int size() const { return channels * height * width; }
};

// k x k convolution, zero "same" padding k/2, stride s. A column holds one map in [c][y][x]
// order, the layout the model file documents.
class Conv2d {
 public:
  Conv2d() = default;
  Conv2d(std::string name, MapShape in, int out_channels, int kernel, int stride, Rng& rng);
  Mat forward(const Mat& x);
  Mat backward(const Mat& dy);
  std::vector<Param*> params() { return {&w, &b}; }
  MapShape in_shape() const { return in_; }
  MapShape out_shape() const { return out_; }
  int kernel() const { return k_; }
  int stride() const { return stride_; }

  Param w;  // out_channels x (in_channels * k * k), columns in [c][ky][kx] order
  Param b;  // out_channels x 1

 private:
  Mat im2col(const double* map) const;  // (in_c * k * k) x (out_h * out_w)
  // Calls f(im2col row, im2col column, map index) for every tap inside the map: the one index
  // walk behind im2col (forward) and its transpose (backward).
  template <typename F>
  void for_each_tap(F&& f) const;
  MapShape in_, out_;
  int k_ = 3, stride_ = 1;
  std::vector<Mat> cols_;  // per sample, from forward
};

// Batch normalisation over the batch dimension, per feature. Training mode normalises with the
// batch's statistics and updates the running ones; inference mode uses the running ones.
class BatchNorm {
 public:
  BatchNorm() = default;
  BatchNorm(std::string name, int features, double momentum = 0.1, double eps = 1e-5);
  Mat forward(const Mat& x, bool training);
  Mat backward(const Mat& dy);  // of the last forward, in its mode
  std::vector<Param*> params() { return {&gamma, &beta}; }

  Param gamma, beta;  // features x 1
  Vec running_mean, running_var;
  double momentum = 0.1, eps = 1e-5;

 private:
  Mat xhat_;
  Vec inv_std_;
  bool training_ = true;
};

class Relu {
 public:
  Mat forward(const Mat& x);
  Mat backward(const Mat& dy) const;

 private:
  Mat mask_;
};

void zero_grad(const std::vector<Param*>& params);

}  // namespace robogan::nn
