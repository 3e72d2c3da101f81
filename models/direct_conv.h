// A direct 2D convolution for the small feature maps of the planners' networks (8 x 8 and 4 x 4 cells,
// 10 to 128 channels, batches of tens of plans), in plain C++ built once per instruction set
// (models/vectorize.h). Per sample: the input zero-padded once, then register blocks of 16 output
// channels (two vectors of 8) by 5 or 6 output positions, the accumulators starting at the bias and
// taking, for each (c_in, k_h, k_w) in order, the repacked weight vector times the input value under
// that tap. At the 8 x 8 sizes oneDNN's AVX2 convolutions reach about two thirds of the FMA peak, and
// in the planner's calls they also reorder between layouts; this loop does neither. The values equal a float reference
// convolution to rounding.
#pragma once

#include <cstddef>
#include <cstdint>

namespace cdas {

struct Conv2dShape {
  int64_t in_channels = 0, out_channels = 0, height = 0, width = 0;
  int64_t kernel_h = 1, kernel_w = 1, stride_h = 1, stride_w = 1, pad_h = 0, pad_w = 0;
  int64_t out_height() const { return (height + 2 * pad_h - kernel_h) / stride_h + 1; }
  int64_t out_width() const { return (width + 2 * pad_w - kernel_w) / stride_w + 1; }
};

// Floats of scratch one call of conv2d_direct needs (the repacked weights and one padded sample).
size_t conv2d_direct_scratch(const Conv2dShape& shape);

// y[b, o, i, j] = bias[o] + sum_{c, p, q} w[o, c, p, q] x[b, c, i s_h - pad_h + p, j s_w - pad_w + q]
// (zero outside the input) for the samples b in [begin, end). x [B, C_in, H, W], w [C_out, C_in, K_h, K_w],
// y [B, C_out, H_out, W_out], all contiguous; bias may be null. `scratch` holds conv2d_direct_scratch floats.
void conv2d_direct(const Conv2dShape& shape, const float* x, const float* w, const float* bias, float* y,
                   int64_t begin, int64_t end, float* scratch);

}  // namespace cdas
