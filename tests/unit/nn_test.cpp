// Finite-difference gradient checks for every layer and for the whole generator and
// discriminator, plus Adam and the per-port softmax.
#include <gtest/gtest.h>

#include <functional>

#include "gan/bgan_loss.hpp"
#include "gan/networks.hpp"
#include "nn/adam.hpp"
#include "nn/layers.hpp"
#include "nn/port_softmax.hpp"

namespace robogan::nn {
namespace {

Mat random_mat(Eigen::Index r, Eigen::Index c, Rng& rng) {
  Mat m(r, c);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = rng.normal();
  return m;
}

// Compares d loss / d x for up to `probes` entries of x by central differences. `loss` must
// recompute everything from x; `analytic` is the gradient backward produced.
void expect_gradient(Mat& x, const Mat& analytic, const std::function<double()>& loss, const std::string& what,
                     int probes = 24, double tol = 1e-5) {
  ASSERT_EQ(x.rows(), analytic.rows()) << what;
  ASSERT_EQ(x.cols(), analytic.cols()) << what;
  Rng rng(7);
  const double h = 1e-6;
  for (int p = 0; p < probes && p < x.size(); ++p) {
    const Eigen::Index i = x.size() <= probes ? p : static_cast<Eigen::Index>(rng.below(static_cast<std::uint32_t>(x.size())));
    const double keep = x.data()[i];
    x.data()[i] = keep + h;
    const double up = loss();
    x.data()[i] = keep - h;
    const double down = loss();
    x.data()[i] = keep;
    const double numeric = (up - down) / (2 * h);
    const double a = analytic.data()[i];
    EXPECT_NEAR(a, numeric, tol * std::max(1.0, std::abs(numeric))) << what << " entry " << i;
  }
}

TEST(GradientCheck, Dense) {
  Rng rng(1);
  Dense layer("d", 5, 3, rng);
  Mat x = random_mat(5, 4, rng);
  const Mat r = random_mat(3, 4, rng);
  auto loss = [&] { return (layer.forward(x).array() * r.array()).sum(); };
  loss();
  zero_grad(layer.params());
  const Mat dx = layer.backward(r);
  const Mat dw = layer.w.grad, db = layer.b.grad;
  expect_gradient(x, dx, loss, "dense input");
  expect_gradient(layer.w.value, dw, loss, "dense weight");
  expect_gradient(layer.b.value, db, loss, "dense bias");
}

class ConvCheck : public ::testing::TestWithParam<int> {};

TEST_P(ConvCheck, Conv2d) {
  Rng rng(2);
  const int stride = GetParam();
  Conv2d layer("c", MapShape{2, 5, 7}, 3, 3, stride, rng);
  EXPECT_EQ(layer.out_shape().height, (5 - 1) / stride + 1);
  EXPECT_EQ(layer.out_shape().width, (7 - 1) / stride + 1);
  Mat x = random_mat(2 * 5 * 7, 3, rng);
  const Mat r = random_mat(layer.out_shape().size(), 3, rng);
  auto loss = [&] { return (layer.forward(x).array() * r.array()).sum(); };
  loss();
  zero_grad(layer.params());
  const Mat dx = layer.backward(r);
  const Mat dw = layer.w.grad, db = layer.b.grad;
  expect_gradient(x, dx, loss, "conv input", 40);
  expect_gradient(layer.w.value, dw, loss, "conv weight", 40);
  expect_gradient(layer.b.value, db, loss, "conv bias");
}
INSTANTIATE_TEST_SUITE_P(Strides, ConvCheck, ::testing::Values(1, 2));

TEST(Conv2d, ComputesACorrelationWithZeroPadding) {
  Rng rng(3);
  Conv2d layer("c", MapShape{1, 3, 3}, 1, 3, 1, rng);
  layer.w.value.setZero();
  layer.w.value(0, 5) = 1.0;  // kernel (ky=1, kx=2): output(y, x) = input(y, x + 1)
  layer.b.value(0, 0) = 0.5;
  Mat x(9, 1);
  for (int i = 0; i < 9; ++i) x(i, 0) = i;
  const Mat y = layer.forward(x);
  EXPECT_DOUBLE_EQ(y(0, 0), 1.5);  // (0,0) <- (0,1) = 1
  EXPECT_DOUBLE_EQ(y(2, 0), 0.5);  // (0,2) <- padding
  EXPECT_DOUBLE_EQ(y(4, 0), 5.5);  // (1,1) <- (1,2) = 5
}

TEST(GradientCheck, BatchNormTrainingMode) {
  Rng rng(4);
  BatchNorm layer("bn", 3);
  layer.gamma.value = random_mat(3, 1, rng);
  layer.beta.value = random_mat(3, 1, rng);
  Mat x = random_mat(3, 6, rng);
  const Mat r = random_mat(3, 6, rng);
  auto loss = [&] { return (layer.forward(x, true).array() * r.array()).sum(); };
  loss();
  zero_grad(layer.params());
  const Mat dx = layer.backward(r);
  const Mat dg = layer.gamma.grad, dbeta = layer.beta.grad;
  expect_gradient(x, dx, loss, "batch-norm input");
  expect_gradient(layer.gamma.value, dg, loss, "batch-norm gamma");
  expect_gradient(layer.beta.value, dbeta, loss, "batch-norm beta");
}

TEST(BatchNorm, InferenceUsesRunningStatistics) {
  BatchNorm layer("bn", 1, /*momentum=*/1.0);
  Mat x(1, 4);
  x << 1, 2, 3, 6;  // mean 3, unbiased variance 14/3
  layer.forward(x, true);
  EXPECT_DOUBLE_EQ(layer.running_mean(0), 3.0);
  EXPECT_NEAR(layer.running_var(0), 14.0 / 3.0, 1e-12);
  Mat one(1, 1);
  one << 3.0;
  EXPECT_NEAR(layer.forward(one, false)(0, 0), 0.0, 1e-12);  // one sample, still normalised by the running stats
}

TEST(GradientCheck, Relu) {
  Rng rng(5);
  Relu layer;
  Mat x = random_mat(4, 5, rng);
  const Mat r = random_mat(4, 5, rng);
  auto loss = [&] { return (layer.forward(x).array() * r.array()).sum(); };
  loss();
  expect_gradient(x, layer.backward(r), loss, "relu input");
}

TEST(PortSoftmax, EachPortSumsToOneAndSamplingFollowsIt) {
  Rng rng(6);
  Mat logits = random_mat(kLogits, 1, rng);
  logits(0 * 4 + 2, 0) = 50.0;  // port 0 is almost surely a wheel
  const Mat p = port_softmax(logits);
  for (int port = 0; port < kPortCount; ++port) EXPECT_NEAR(p.col(0).segment(port * 4, 4).sum(), 1.0, 1e-12);
  const Design d = sample_design(p, 0, rng);
  EXPECT_EQ(d.ports[0], Module::kWheel);
  double expect = 0;
  for (int port = 0; port < kPortCount; ++port) expect += std::log(p(port * 4 + static_cast<int>(d.ports[static_cast<std::size_t>(port)]), 0));
  EXPECT_NEAR(log_prob(logits, 0, d), expect, 1e-12);
}

TEST(GradientCheck, BganGeneratorLossWrtLogits) {
  Rng rng(8);
  const int n = 3, m = 5;
  Mat logits = random_mat(kLogits, n, rng);
  const Mat probs = port_softmax(logits);
  std::vector<Design> samples;
  std::vector<double> d_logits;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < m; ++k) {
      samples.push_back(sample_design(probs, i, rng));
      d_logits.push_back(2.0 * rng.normal());
    }
  const auto l = gan::bgan_generator_loss(logits, samples, d_logits, m);
  EXPECT_GE(l.mean_ess, 1.0);
  EXPECT_LE(l.mean_ess, m);
  expect_gradient(logits, l.dlogits, [&] { return gan::bgan_generator_loss(logits, samples, d_logits, m).loss; }, "bgan logits", 72);
}

TEST(GradientCheck, DiscriminatorBce) {
  Rng rng(9);
  Mat real = random_mat(1, 4, rng), fake = random_mat(1, 3, rng);
  const auto l = gan::discriminator_bce(real, fake);
  auto loss = [&] { return gan::discriminator_bce(real, fake).loss; };
  expect_gradient(real, l.dreal, loss, "bce real");
  expect_gradient(fake, l.dfake, loss, "bce fake");
}

gan::NetConfig small_net() {
  gan::NetConfig c;
  c.feature_dim = 4;
  c.conv_channels = 3;
  c.hidden = 6;
  c.hidden_layers = 2;
  return c;
}

Mat random_maps(int terrains, Rng& rng) { return 0.5 * random_mat(kMapCells, terrains, rng).cwiseAbs(); }

// Biases start at zero, so a unit whose inputs are all zero (padding, a dead ReLU) sits exactly
// on the ReLU kink, where central differences read 1/2. Random biases move every unit off it.
void randomise_biases(const std::vector<Param*>& params, Rng& rng) {
  for (Param* p : params)
    if (p->name.size() > 2 && p->name.substr(p->name.size() - 2) == ".b") p->value = 0.1 * random_mat(p->value.rows(), 1, rng);
}

TEST(GradientCheck, WholeGeneratorUnderTheBganLoss) {
  Rng rng(10);
  gan::Generator g(small_net(), rng);
  randomise_biases(g.params(), rng);
  Mat maps = random_maps(2, rng);
  const std::vector<int> terrain_of{0, 0, 1, 1, 1};
  const Mat z = gan::latent_batch(4, 5, rng);
  const int m = 4;
  const Mat probs = port_softmax(g.forward(maps, terrain_of, z, true));
  std::vector<Design> samples;
  std::vector<double> d_logits;
  for (int i = 0; i < 5; ++i)
    for (int k = 0; k < m; ++k) {
      samples.push_back(sample_design(probs, i, rng));
      d_logits.push_back(rng.normal());
    }
  auto loss = [&] { return gan::bgan_generator_loss(g.forward(maps, terrain_of, z, true), samples, d_logits, m).loss; };
  const Mat logits = g.forward(maps, terrain_of, z, true);
  zero_grad(g.params());
  g.backward(gan::bgan_generator_loss(logits, samples, d_logits, m).dlogits);
  std::vector<Mat> grads;
  for (Param* p : g.params()) grads.push_back(p->grad);
  const auto params = g.params();
  for (std::size_t i = 0; i < params.size(); ++i) expect_gradient(params[i]->value, grads[i], loss, params[i]->name, 12);
}

TEST(GradientCheck, WholeDiscriminatorUnderTheBce) {
  Rng rng(11);
  gan::Discriminator d(small_net(), rng);
  randomise_biases(d.params(), rng);
  Mat maps = random_maps(2, rng);
  const std::vector<int> terrain_of{0, 1, 1, 0};
  const std::vector<Design> designs{design_from_index(5), design_from_index(900), design_from_index(4000), design_from_index(17)};
  const Mat hot = gan::one_hot_batch(designs);
  auto loss = [&] {
    const Mat l = d.forward(maps, terrain_of, hot);
    return gan::discriminator_bce(l.leftCols(2), l.rightCols(2)).loss;
  };
  const Mat l = d.forward(maps, terrain_of, hot);
  const auto bce = gan::discriminator_bce(l.leftCols(2), l.rightCols(2));
  Mat grad(1, 4);
  grad << bce.dreal, bce.dfake;
  zero_grad(d.params());
  d.backward(grad);
  std::vector<Mat> grads;
  for (Param* p : d.params()) grads.push_back(p->grad);
  const auto params = d.params();
  for (std::size_t i = 0; i < params.size(); ++i) expect_gradient(params[i]->value, grads[i], loss, params[i]->name, 12);
}

TEST(Generator, DependsOnTheTerrainInTrainingMode) {
  // With several terrains in a batch, batch norm must not erase the terrain feature.
  Rng rng(12);
  gan::Generator g(small_net(), rng);
  Mat maps = random_maps(2, rng);
  const Mat z = gan::latent_batch(4, 1, rng);
  Mat zz(4, 2);
  zz << z, z;  // the same z on two terrains
  const std::vector<int> terrain_of{0, 1};
  const Mat logits = g.forward(maps, terrain_of, zz, true);
  EXPECT_GT((logits.col(0) - logits.col(1)).norm(), 1e-6);
}

TEST(Adam, MinimisesAQuadratic) {
  Param p;
  p.init("x", 2, 1);
  p.value << 3.0, -2.0;
  Adam opt({&p}, AdamConfig{0.1, 0.9, 0.999, 1e-8});
  for (int i = 0; i < 500; ++i) {
    p.grad = 2.0 * p.value;  // d/dx |x|^2
    opt.step();
  }
  EXPECT_LT(p.value.norm(), 0.05);
  EXPECT_EQ(opt.t, 500);
}

}  // namespace
}  // namespace robogan::nn
