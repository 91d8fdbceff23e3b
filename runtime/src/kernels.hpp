// The few dense kernels the generator needs, in plain loops the compiler vectorises: batched
// products keep the batch (spatial positions or latent samples) innermost and contiguous, so
// no reassociation of sums is needed and results do not depend on the vector width.
#pragma once

namespace robogan::runtime {

// y[o][j] = base[o] + sum_i w[o * ldw + i] * x[i][j] for j < n, then max(0, .) when relu.
inline void batched_dense(const float* w, int ldw, int out, int in, const float* __restrict__ x, int n,
                          const float* base, bool relu, float* __restrict__ y) {
  for (int o = 0; o < out; ++o) {
    float* __restrict__ row = y + static_cast<long>(o) * n;
    const float b = base[o];
    for (int j = 0; j < n; ++j) row[j] = b;
    const float* wo = w + static_cast<long>(o) * ldw;
    for (int i = 0; i < in; ++i) {
      const float wi = wo[i];
      const float* __restrict__ xi = x + static_cast<long>(i) * n;
      for (int j = 0; j < n; ++j) row[j] += wi * xi[j];
    }
    if (relu)
      for (int j = 0; j < n; ++j) row[j] = row[j] > 0.0f ? row[j] : 0.0f;
  }
}

// Dot product with eight independent partial sums (a fixed order, vectorisable).
inline float dot(const float* __restrict__ a, const float* __restrict__ b, int n) {
  float acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  int i = 0;
  for (; i + 8 <= n; i += 8)
    for (int l = 0; l < 8; ++l) acc[l] += a[i + l] * b[i + l];
  float tail = 0.0f;
  for (; i < n; ++i) tail += a[i] * b[i];
  return ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7])) + tail;
}

// sum_i w[i] * max(0, a[i] + b[i]), with eight partial sums as dot's: a hidden layer whose input
// sum is split in two, then ReLU, then a one-output layer.
inline float relu_sum_dot(const float* __restrict__ a, const float* __restrict__ b, const float* __restrict__ w, int n) {
  float acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  int i = 0;
  for (; i + 8 <= n; i += 8)
    for (int l = 0; l < 8; ++l) {
      const float v = a[i + l] + b[i + l];
      acc[l] += w[i + l] * (v > 0.0f ? v : 0.0f);
    }
  float tail = 0.0f;
  for (; i < n; ++i) {
    const float v = a[i] + b[i];
    tail += w[i] * (v > 0.0f ? v : 0.0f);
  }
  return ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7])) + tail;
}

// im2col for a k x k "same" convolution: cols[(c * k + ky) * k + kx][oy * out_w + ox] is the
// input at (c, oy * stride + ky - k/2, ox * stride + kx - k/2), zero outside the map.
inline void im2col(const float* in, int channels, int in_h, int in_w, int k, int stride, int out_h, int out_w,
                   float* __restrict__ cols) {
  const int pad = k / 2;
  const int positions = out_h * out_w;
  for (int c = 0; c < channels; ++c)
    for (int ky = 0; ky < k; ++ky)
      for (int kx = 0; kx < k; ++kx) {
        float* row = cols + static_cast<long>((c * k + ky) * k + kx) * positions;
        for (int oy = 0; oy < out_h; ++oy) {
          const int iy = oy * stride + ky - pad;
          for (int ox = 0; ox < out_w; ++ox) {
            const int ix = ox * stride + kx - pad;
            row[oy * out_w + ox] =
                (iy >= 0 && iy < in_h && ix >= 0 && ix < in_w) ? in[(static_cast<long>(c) * in_h + iy) * in_w + ix] : 0.0f;
          }
        }
      }
}

}  // namespace robogan::runtime
