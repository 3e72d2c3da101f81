#include "models/direct_conv.h"

#include <algorithm>
#include <cstring>

#include "models/vectorize.h"

namespace cdas {

namespace {

typedef float Lanes8 __attribute__((vector_size(32)));
constexpr int64_t kBlockChannels = 16;  // output channels per register block: two vectors of 8
constexpr int64_t kBlockPositions = 6;  // most output positions per register block: 6 x 2 accumulators

__attribute__((always_inline)) inline Lanes8 load8(const float* p) {
  Lanes8 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

__attribute__((always_inline)) inline void store8(float* p, Lanes8 v) { std::memcpy(p, &v, sizeof v); }

int64_t rounded_channels(const Conv2dShape& s) {
  return (s.out_channels + kBlockChannels - 1) / kBlockChannels * kBlockChannels;
}

bool has_padding(const Conv2dShape& s) { return s.pad_h > 0 || s.pad_w > 0; }

int64_t padded_size(const Conv2dShape& s) {
  return has_padding(s) ? s.in_channels * (s.height + 2 * s.pad_h) * (s.width + 2 * s.pad_w) : 0;
}

// The sample zero-padded: [C, H + 2 pad_h, W + 2 pad_w]. Only the interior is written, so the
// border stays as the caller left it (zero).
template <int W>
__attribute__((always_inline)) inline void pad_sample(const Conv2dShape& s, const float* x, float* padded) {
  const int64_t w = W > 0 ? W : s.width, H = s.height, Hp = H + 2 * s.pad_h, Wp = w + 2 * s.pad_w;
  for (int64_t c = 0; c < s.in_channels; ++c)
    for (int64_t i = 0; i < H; ++i)
      std::memcpy(padded + (c * Hp + i + s.pad_h) * Wp + s.pad_w, x + (c * H + i) * w, sizeof(float) * static_cast<size_t>(w));
}

// R output positions from s0 by 16 output channels from o0: the accumulators start at the bias and
// take, for each (c, p, q) in order, the weight vector wt[(c, p, q), o0 .. o0 + 16] times the input
// value under that tap (broadcast from the padded sample `src`, row stride Wp, plane stride `plane`).
// KW > 0 fixes the kernel width.
template <int R, int KW>
__attribute__((always_inline)) inline void product_block(const Conv2dShape& s, const float* src, int64_t Wp,
                                                         int64_t plane, const float* wt, int64_t O16, const float* bt,
                                                         int64_t s0, float* y, int64_t o0, int64_t positions) {
  const int64_t OW = s.out_width(), kh = s.kernel_h, kw = KW > 0 ? KW : s.kernel_w;
  const float* at[R];
  for (int r = 0; r < R; ++r) {
    const int64_t i = (s0 + r) / OW, j = (s0 + r) % OW;
    at[r] = src + i * s.stride_h * Wp + j * s.stride_w;
  }
  Lanes8 acc[R][2];
  const Lanes8 b0 = load8(bt), b1 = load8(bt + 8);
  for (int r = 0; r < R; ++r) {
    acc[r][0] = b0;
    acc[r][1] = b1;
  }
  const float* wk = wt;
  for (int64_t c = 0; c < s.in_channels; ++c)
    for (int64_t p = 0; p < kh; ++p) {
      const int64_t off = c * plane + p * Wp;
      for (int64_t q = 0; q < kw; ++q, wk += O16) {
        const Lanes8 w0 = load8(wk), w1 = load8(wk + 8);
        for (int r = 0; r < R; ++r) {
          const float v = at[r][off + q];
          acc[r][0] += v * w0;
          acc[r][1] += v * w1;
        }
      }
    }
  const int64_t channels = std::min<int64_t>(kBlockChannels, s.out_channels - o0);
  for (int r = 0; r < R; ++r) {
    float out[kBlockChannels];
    store8(out, acc[r][0]);
    store8(out + 8, acc[r][1]);
    float* yr = y + o0 * positions + s0 + r;
    for (int64_t o = 0; o < channels; ++o) yr[o * positions] = out[o];
  }
}

template <int KW>
__attribute__((always_inline)) inline void product(const Conv2dShape& s, const float* src, int64_t Wp, int64_t plane,
                                                   const float* wt, int64_t O16, const float* bt, float* y,
                                                   int64_t positions) {
  // the positions in n blocks of 6 or 5 (the last ones of fewer when there are fewer than 5)
  const int64_t n = (positions + kBlockPositions - 1) / kBlockPositions;
  for (int64_t o0 = 0; o0 < s.out_channels; o0 += kBlockChannels)
    for (int64_t blk = 0, s0 = 0; blk < n; ++blk) {
      const int64_t left = positions - s0, rows = left / (n - blk) + (left % (n - blk) != 0);
      const float* w = wt + o0;
      const float* b = bt + o0;
      switch (rows) {
        case 6: product_block<6, KW>(s, src, Wp, plane, w, O16, b, s0, y, o0, positions); break;
        case 5: product_block<5, KW>(s, src, Wp, plane, w, O16, b, s0, y, o0, positions); break;
        case 4: product_block<4, KW>(s, src, Wp, plane, w, O16, b, s0, y, o0, positions); break;
        case 3: product_block<3, KW>(s, src, Wp, plane, w, O16, b, s0, y, o0, positions); break;
        case 2: product_block<2, KW>(s, src, Wp, plane, w, O16, b, s0, y, o0, positions); break;
        default: product_block<1, KW>(s, src, Wp, plane, w, O16, b, s0, y, o0, positions); break;
      }
      s0 += rows;
    }
}

CDAS_VECTOR_CLONES void conv2d_direct_samples(const Conv2dShape& s, const float* x, const float* w, const float* bias,
                                              float* y, int64_t begin, int64_t end, float* scratch) {
  const int64_t K = s.in_channels * s.kernel_h * s.kernel_w, O = s.out_channels, O16 = rounded_channels(s);
  const int64_t positions = s.out_height() * s.out_width(), in_size = s.in_channels * s.height * s.width;
  // the weights as [(c, p, q), output channel], the channels rounded up to whole blocks with zeros
  float* wt = scratch;
  float* bt = wt + K * O16;
  float* padded = bt + O16;
  for (int64_t k = 0; k < K; ++k)
    for (int64_t o = 0; o < O16; ++o) wt[k * O16 + o] = o < O ? w[o * K + k] : 0.0f;
  for (int64_t o = 0; o < O16; ++o) bt[o] = bias && o < O ? bias[o] : 0.0f;
  const bool pad = has_padding(s);
  if (pad) std::fill(padded, padded + padded_size(s), 0.0f);
  const int64_t Wp = s.width + 2 * s.pad_w, plane = (s.height + 2 * s.pad_h) * Wp;
  for (int64_t b = begin; b < end; ++b) {
    const float* src = x + b * in_size;
    if (pad) {
      if (s.width == 8) pad_sample<8>(s, src, padded);
      else if (s.width == 4) pad_sample<4>(s, src, padded);
      else pad_sample<0>(s, src, padded);
      src = padded;
    }
    float* yb = y + b * O * positions;
    if (s.kernel_w == 3) product<3>(s, src, Wp, plane, wt, O16, bt, yb, positions);
    else if (s.kernel_w == 1) product<1>(s, src, Wp, plane, wt, O16, bt, yb, positions);
    else product<0>(s, src, Wp, plane, wt, O16, bt, yb, positions);
  }
}

}  // namespace

size_t conv2d_direct_scratch(const Conv2dShape& s) {
  const int64_t K = s.in_channels * s.kernel_h * s.kernel_w;
  return static_cast<size_t>((K + 1) * rounded_channels(s) + padded_size(s));
}

void conv2d_direct(const Conv2dShape& s, const float* x, const float* w, const float* bias, float* y, int64_t begin,
                   int64_t end, float* scratch) {
  conv2d_direct_samples(s, x, w, bias, y, begin, end, scratch);
}

}  // namespace cdas
