#include "models/layers.h"

#include <ATen/record_function.h>

#include <ATen/Parallel.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "models/cpu_isa.h"
#include "models/direct_conv.h"
#include "models/vectorize.h"

namespace cdas {

namespace {
// n = e^x (e^x + 2) with x clamped at 20 (where tanh(softplus(x)) is 1 in float), computed in place.
torch::Tensor mish_n(const torch::Tensor& x) {
  auto e = x.clamp_max(20.0).exp_();
  auto n = e + 2.0;
  return n.mul_(e);
}

torch::Tensor mish_values(const torch::Tensor& x) {
  auto n = mish_n(x);
  auto out = x * n;
  return out.div_(n.add_(2.0));
}

class MishFunction : public torch::autograd::Function<MishFunction> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& x) {
    ctx->save_for_backward({x});
    return mish_values(x);
  }
  // d mish / dx = tanh(sp) + x (1 - tanh^2(sp)) sigmoid(x), with tanh(sp) = n / (n + 2) and
  // sigmoid(x) = e / (1 + e).
  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grad) {
    const auto x = ctx->get_saved_variables()[0];
    auto e = x.clamp_max(20.0).exp_();
    auto n = (e + 2.0).mul_(e);
    auto tsp = n.div_(n + 2.0);
    auto sig = e.div_(e + 1.0);
    auto d = (1.0 - tsp * tsp).mul_(sig).mul_(x).add_(tsp);
    return {grad[0] * d};
  }
};
}  // namespace

torch::Tensor mish(const torch::Tensor& x) {
  if (!x.device().is_cpu()) return torch::mish(x);
  RECORD_FUNCTION("cdas::mish", c10::ArrayRef<const c10::IValue>{});
  if (torch::GradMode::is_enabled() && x.requires_grad()) return MishFunction::apply(x);
  return mish_values(x);
}

torch::Tensor sinusoidal_embedding(const torch::Tensor& t, int64_t dim) {
  const int64_t half = dim / 2;
  const double scale = std::log(10000.0) / std::max<int64_t>(1, half - 1);
  auto freqs = torch::exp(torch::arange(half, t.options().dtype(torch::kFloat32)) * -scale);
  auto args = t.to(torch::kFloat32).unsqueeze(1) * freqs.unsqueeze(0);
  auto emb = torch::cat({args.sin(), args.cos()}, 1);
  if (dim % 2 == 1) emb = torch::cat({emb, torch::zeros({emb.size(0), 1}, emb.options())}, 1);
  return emb;
}

TimeEmbeddingImpl::TimeEmbeddingImpl(const TimeEmbeddingOptions& o) : options(o) { reset(); }

void TimeEmbeddingImpl::reset() {
  fc1 = register_module("fc1", torch::nn::Linear(options.dim(), 4 * options.dim()));
  fc2 = register_module("fc2", torch::nn::Linear(4 * options.dim(), options.dim()));
}

torch::Tensor TimeEmbeddingImpl::forward(const torch::Tensor& t) {
  return fc2(cdas::mish(fc1(sinusoidal_embedding(t, options.dim()))));
}

FiLMImpl::FiLMImpl(const FiLMOptions& o) : options(o) { reset(); }

void FiLMImpl::reset() { proj = register_module("proj", torch::nn::Linear(options.cond_dim(), 2 * options.channels())); }

torch::Tensor FiLMImpl::scale_shift(const torch::Tensor& cond) { return scale_shift_of_activated(cdas::mish(cond)); }

torch::Tensor FiLMImpl::scale_shift_of_activated(const torch::Tensor& mish_cond) {
  return proj(mish_cond).view({mish_cond.size(0), 2, options.channels()});
}

torch::Tensor FiLMImpl::forward(const torch::Tensor& x, const torch::Tensor& cond) {
  auto ss = scale_shift(cond).unsqueeze(3).unsqueeze(4);
  return ss.select(1, 0) * x + ss.select(1, 1);
}

namespace {

// e^x for x <= 20 (the only range Mish needs it in) as 2^n 2^f, n = round(x log2 e), |f| <= 1/2,
// 2^f by its degree-6 Taylor polynomial (coefficients ln2^k / k!, relative error < 2e-7): plain
// arithmetic, so the loops calling it vectorise.
__attribute__((always_inline)) inline float exp_upto20(float x) {
  x = x > -87.0f ? x : -87.0f;
  const float t = x * 1.4426950408889634f;
  const float n = (t + 12582912.0f) - 12582912.0f;  // round to nearest: 1.5 * 2^23 leaves no fraction bits
  const float f = t - n;
  float p = 1.5403530393381609e-4f;
  p = p * f + 1.3333558146428443e-3f;
  p = p * f + 9.6181291076284772e-3f;
  p = p * f + 5.5504108664821580e-2f;
  p = p * f + 2.4022650695910071e-1f;
  p = p * f + 6.9314718055994531e-1f;
  p = p * f + 1.0f;
  const int32_t bits = (static_cast<int32_t>(n) + 127) << 23;
  float scale;
  std::memcpy(&scale, &bits, sizeof scale);
  return p * scale;
}

// One batch element of GroupNorm -> Mish -> (* scale + shift) -> (+ residual): C channels of S
// spatial values in G groups. S is a template argument for the common sizes so that the inner
// loops have a fixed length (no remainder loops: the 1 x 16 grid has 2 channels of 16 values per
// group); S = 0 is the generic version.
template <int S, bool kResidual>
__attribute__((always_inline)) inline void norm_mish_sample(const float* x, float* y, const float* res, int64_t C,
                                                            int64_t G, int64_t spatial, const float* gamma,
                                                            const float* beta, const float* scale, const float* shift,
                                                            float eps, float* stats) {
  const int64_t sp = S > 0 ? S : spatial, per = C / G, count = per * sp;
  // every group's statistics first, then the outputs: the groups' reductions are independent
  // chains that the CPU overlaps, where one group's chain after another's outputs would wait
  constexpr int64_t kMaxGroups = 64;
  float means[kMaxGroups], rstds[kMaxGroups];
  for (int64_t g0 = 0; g0 < G; g0 += kMaxGroups) {
    const int64_t g1 = g0 + kMaxGroups < G ? g0 + kMaxGroups : G;
    for (int64_t g = g0; g < g1; ++g) {
      const float* xg = x + g * count;
      float sum = 0;
#pragma omp simd reduction(+ : sum)
      for (int64_t i = 0; i < count; ++i) sum += xg[i];
      means[g - g0] = sum / static_cast<float>(count);
    }
    for (int64_t g = g0; g < g1; ++g) {
      const float* xg = x + g * count;
      const float mean = means[g - g0];
      float sq = 0;
#pragma omp simd reduction(+ : sq)
      for (int64_t i = 0; i < count; ++i) sq += (xg[i] - mean) * (xg[i] - mean);
      rstds[g - g0] = 1.0f / std::sqrt(sq / static_cast<float>(count) + eps);
      if (stats) {
        stats[2 * g] = mean;
        stats[2 * g + 1] = rstds[g - g0];
      }
    }
    for (int64_t c = g0 * per; c < g1 * per; ++c) {
      const float mean = means[c / per - g0], rstd = rstds[c / per - g0];
      const float ac = rstd * gamma[c], bc = beta[c] - mean * ac;
      const float sc = scale ? scale[c] : 1.0f, sh = shift ? shift[c] : 0.0f;
      const float* xc = x + c * sp;
      float* yc = y + c * sp;
#pragma omp simd
      for (int64_t i = 0; i < sp; ++i) {
        const float v = xc[i] * ac + bc;
        const float e = exp_upto20(v < 20.0f ? v : 20.0f);
        const float n = e * (e + 2.0f);
        float out = v * n / (n + 2.0f) * sc + sh;
        if constexpr (kResidual) out += res[c * sp + i];
        yc[i] = out;
      }
    }
  }
}

template <bool kResidual>
CDAS_VECTOR_CLONES void group_norm_mish_samples(int64_t begin, int64_t end, const float* x, float* y, const float* res,
                                                int64_t C, int64_t G, int64_t spatial, const float* gamma,
                                                const float* beta, const float* scale, const float* shift,
                                                int64_t ss_stride, float eps, float* stats) {
  for (int64_t b = begin; b < end; ++b) {
    const int64_t off = b * C * spatial;
    const float* r = kResidual ? res + off : nullptr;
    const float* sc = scale ? scale + b * ss_stride : nullptr;
    const float* sh = shift ? shift + b * ss_stride : nullptr;
    float* st = stats ? stats + b * 2 * G : nullptr;
    switch (spatial) {
      case 8: norm_mish_sample<8, kResidual>(x + off, y + off, r, C, G, spatial, gamma, beta, sc, sh, eps, st); break;
      case 16: norm_mish_sample<16, kResidual>(x + off, y + off, r, C, G, spatial, gamma, beta, sc, sh, eps, st); break;
      case 64: norm_mish_sample<64, kResidual>(x + off, y + off, r, C, G, spatial, gamma, beta, sc, sh, eps, st); break;
      default: norm_mish_sample<0, kResidual>(x + off, y + off, r, C, G, spatial, gamma, beta, sc, sh, eps, st);
    }
  }
}

// The backward of one batch element. With v = a_c x + b_c (the normalised, affine input),
// m = mish(v) and y = m * scale_c + shift_c + residual: d shift_c = sum dy, d scale_c = sum dy m,
// dv = dy scale_c mish'(v), d gamma_c = sum dv xhat, d beta_c = sum dv, and per group
// dx = rstd (dxhat - mean(dxhat) - xhat mean(dxhat xhat)) with dxhat = dv gamma_c (so the group
// sums are sum_c gamma_c d beta_c and sum_c gamma_c d gamma_c).
// mish'(v) = t + v (1 - t^2) s, t = n / (n + 2) = tanh(softplus v), s = e / (1 + e) = sigmoid v,
// both from one reciprocal.
template <int S, bool kFilm>
__attribute__((always_inline)) inline void norm_mish_backward_sample(
    const float* x, const float* dy, float* dx, int64_t C, int64_t G, int64_t spatial, const float* gamma,
    const float* beta, const float* scale, const float* stats, float* dgamma, float* dbeta, float* dscale,
    float* dshift) {
  const int64_t sp = S > 0 ? S : spatial, per = C / G, count = per * sp;
  const float inv_count = 1.0f / static_cast<float>(count);
  for (int64_t g = 0; g < G; ++g) {
    const float mean = stats[2 * g], rstd = stats[2 * g + 1];
    float s1 = 0, s2 = 0;
    for (int64_t c = g * per; c < (g + 1) * per; ++c) {
      const float ac = rstd * gamma[c], bc = beta[c] - mean * ac;
      const float sc = kFilm ? scale[c] : 1.0f;
      const float* xc = x + c * sp;
      const float* dyc = dy + c * sp;
      float* dvc = dx + c * sp;
      float sum_dy = 0, sum_dym = 0, sum_dv = 0, sum_dvx = 0;
#pragma omp simd reduction(+ : sum_dy, sum_dym, sum_dv, sum_dvx)
      for (int64_t i = 0; i < sp; ++i) {
        const float v = xc[i] * ac + bc;
        const float e = exp_upto20(v < 20.0f ? v : 20.0f);
        const float n = e * (e + 2.0f);
        const float r = 1.0f / ((n + 2.0f) * (1.0f + e));
        const float t = n * (1.0f + e) * r;
        const float sig = e * (n + 2.0f) * r;
        const float d = t + v * (1.0f - t * t) * sig;
        const float dv = dyc[i] * sc * d;
        if constexpr (kFilm) {
          sum_dy += dyc[i];
          sum_dym += dyc[i] * v * t;
        }
        sum_dv += dv;
        sum_dvx += dv * (xc[i] - mean);
        dvc[i] = dv;
      }
      sum_dvx *= rstd;
      dgamma[c] = sum_dvx;
      dbeta[c] = sum_dv;
      if constexpr (kFilm) {
        dscale[c] = sum_dym;
        dshift[c] = sum_dy;
      }
      s1 += gamma[c] * sum_dv;
      s2 += gamma[c] * sum_dvx;
    }
    const float m1 = s1 * inv_count, m2 = s2 * inv_count * rstd;
    for (int64_t c = g * per; c < (g + 1) * per; ++c) {
      const float gc = rstd * gamma[c], off = rstd * (m1 - mean * m2), slope = rstd * m2;
      const float* xc = x + c * sp;
      float* dxc = dx + c * sp;
#pragma omp simd
      for (int64_t i = 0; i < sp; ++i) dxc[i] = gc * dxc[i] - off - slope * xc[i];
    }
  }
}

template <bool kFilm>
CDAS_VECTOR_CLONES void group_norm_mish_backward_samples(int64_t begin, int64_t end, const float* x, const float* dy,
                                                         float* dx, int64_t C, int64_t G, int64_t spatial,
                                                         const float* gamma, const float* beta, const float* scale,
                                                         const float* stats, float* dgamma, float* dbeta, float* dscale,
                                                         float* dshift) {
  for (int64_t b = begin; b < end; ++b) {
    const int64_t off = b * C * spatial;
    const float* sc = kFilm ? scale + b * C : nullptr;
    const float* st = stats + b * 2 * G;
    float* dg = dgamma + b * C;
    float* db = dbeta + b * C;
    float* dsc = kFilm ? dscale + b * C : nullptr;
    float* dsh = kFilm ? dshift + b * C : nullptr;
    switch (spatial) {
      case 8: norm_mish_backward_sample<8, kFilm>(x + off, dy + off, dx + off, C, G, spatial, gamma, beta, sc, st, dg, db, dsc, dsh); break;
      case 16: norm_mish_backward_sample<16, kFilm>(x + off, dy + off, dx + off, C, G, spatial, gamma, beta, sc, st, dg, db, dsc, dsh); break;
      case 64: norm_mish_backward_sample<64, kFilm>(x + off, dy + off, dx + off, C, G, spatial, gamma, beta, sc, st, dg, db, dsc, dsh); break;
      default: norm_mish_backward_sample<0, kFilm>(x + off, dy + off, dx + off, C, G, spatial, gamma, beta, sc, st, dg, db, dsc, dsh);
    }
  }
}

// x itself when contiguous (no dispatch), else a contiguous copy.
torch::Tensor contiguous(const torch::Tensor& x) { return x.is_contiguous() ? x : x.contiguous(); }

struct NormMishInputs {
  torch::Tensor x, scale, shift, residual, gamma, beta;  // contiguous; scale / shift [B, C] or one row
  int64_t B = 0, C = 0, S = 0, G = 0, ss_stride = 0;
  float eps = 1e-5f;
};

NormMishInputs norm_mish_inputs(const torch::Tensor& x, const torch::Tensor& gamma, const torch::Tensor& beta,
                                int64_t groups, double eps, const torch::Tensor& scale, const torch::Tensor& shift,
                                const torch::Tensor& residual) {
  NormMishInputs in;
  in.x = contiguous(x);
  in.B = in.x.size(0);
  in.C = in.x.size(1);
  in.S = in.x.numel() / std::max<int64_t>(1, in.B * in.C);
  in.G = groups;
  // scale and shift rows may be one row broadcast along the batch (stride 0): read it in place
  const bool shared = scale.defined() && in.B > 1 && scale.stride(0) == 0 && shift.stride(0) == 0;
  in.scale = !scale.defined() ? scale : contiguous(shared ? scale.select(0, 0) : scale);
  in.shift = !shift.defined() ? shift : contiguous(shared ? shift.select(0, 0) : shift);
  in.ss_stride = shared ? 0 : in.C;
  in.residual = residual.defined() ? contiguous(residual) : residual;
  in.gamma = contiguous(gamma);
  in.beta = contiguous(beta);
  in.eps = static_cast<float>(eps);
  return in;
}

// The fused forward; with `stats` ([B, G, 2] floats) it also keeps each group's mean and 1 / std.
torch::Tensor norm_mish_forward(const NormMishInputs& in, float* stats) {
  auto y = torch::empty_like(in.x);
  const float* X = in.x.data_ptr<float>();
  const float* R = in.residual.defined() ? in.residual.data_ptr<float>() : nullptr;
  const float* SC = in.scale.defined() ? in.scale.data_ptr<float>() : nullptr;
  const float* SH = in.shift.defined() ? in.shift.data_ptr<float>() : nullptr;
  float* Y = y.data_ptr<float>();
  const float* gm = in.gamma.data_ptr<float>();
  const float* bt = in.beta.data_ptr<float>();
  const int64_t C = in.C, G = in.G, S = in.S, ss = in.ss_stride;
  const float eps = in.eps;
  at::parallel_for(0, in.B, 1, [&](int64_t begin, int64_t end) {
    if (R)
      group_norm_mish_samples<true>(begin, end, X, Y, R, C, G, S, gm, bt, SC, SH, ss, eps, stats);
    else
      group_norm_mish_samples<false>(begin, end, X, Y, R, C, G, S, gm, bt, SC, SH, ss, eps, stats);
  });
  return y;
}

// Training: the fused forward, and a fused backward for x, gamma, beta, scale, shift and the residual
// (first-order only).
class GroupNormMishFunction : public torch::autograd::Function<GroupNormMishFunction> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& x,
                               const torch::Tensor& gamma, const torch::Tensor& beta, const torch::Tensor& scale,
                               const torch::Tensor& shift, const torch::Tensor& residual, int64_t groups, double eps) {
    const bool has_scale = scale.numel() > 0, has_residual = residual.numel() > 0;
    const torch::Tensor absent;
    const NormMishInputs in = norm_mish_inputs(x, gamma, beta, groups, eps, has_scale ? scale : absent,
                                               has_scale ? shift : absent, has_residual ? residual : absent);
    auto stats = torch::empty({in.B, in.G, 2}, in.x.options());
    auto y = norm_mish_forward(in, stats.data_ptr<float>());
    ctx->save_for_backward({in.x, in.gamma, in.beta, has_scale ? scale.contiguous() : scale, stats});
    ctx->saved_data["groups"] = groups;
    ctx->saved_data["scale"] = has_scale;
    ctx->saved_data["residual"] = has_residual;
    return y;
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grad) {
    RECORD_FUNCTION("cdas::group_norm_mish_backward", c10::ArrayRef<const c10::IValue>{});
    const auto saved = ctx->get_saved_variables();
    const auto &x = saved[0], &gamma = saved[1], &beta = saved[2], &scale = saved[3], &stats = saved[4];
    const bool has_scale = ctx->saved_data["scale"].toBool(), has_residual = ctx->saved_data["residual"].toBool();
    const int64_t G = ctx->saved_data["groups"].toInt();
    const auto dy = grad[0].contiguous();
    const int64_t B = x.size(0), C = x.size(1), S = x.numel() / std::max<int64_t>(1, B * C);
    auto dx = torch::empty_like(x);
    auto dgamma = torch::empty({B, C}, x.options()), dbeta = torch::empty({B, C}, x.options());
    torch::Tensor dscale, dshift;
    if (has_scale) {
      dscale = torch::empty({B, C}, x.options());
      dshift = torch::empty({B, C}, x.options());
    }
    const float* X = x.data_ptr<float>();
    const float* DY = dy.data_ptr<float>();
    float* DX = dx.data_ptr<float>();
    const float* gm = gamma.data_ptr<float>();
    const float* bt = beta.data_ptr<float>();
    const float* SC = has_scale ? scale.data_ptr<float>() : nullptr;
    const float* ST = stats.data_ptr<float>();
    float* DG = dgamma.data_ptr<float>();
    float* DB = dbeta.data_ptr<float>();
    float* DSC = has_scale ? dscale.data_ptr<float>() : nullptr;
    float* DSH = has_scale ? dshift.data_ptr<float>() : nullptr;
    at::parallel_for(0, B, 1, [&](int64_t begin, int64_t end) {
      if (has_scale)
        group_norm_mish_backward_samples<true>(begin, end, X, DY, DX, C, G, S, gm, bt, SC, ST, DG, DB, DSC, DSH);
      else
        group_norm_mish_backward_samples<false>(begin, end, X, DY, DX, C, G, S, gm, bt, SC, ST, DG, DB, DSC, DSH);
    });
    return {dx, dgamma.sum(0), dbeta.sum(0), dscale, dshift, has_residual ? dy : torch::Tensor(), torch::Tensor(),
            torch::Tensor()};
  }
};

}  // namespace

torch::Tensor group_norm_mish(const torch::Tensor& x, const torch::nn::GroupNormImpl& norm, const torch::Tensor& scale,
                              const torch::Tensor& shift, const torch::Tensor& residual) {
  const bool cpu_float = x.device().is_cpu() && x.scalar_type() == torch::kFloat32 && norm.options.affine();
  const int64_t groups = norm.options.num_groups();
  if (cpu_float && !torch::GradMode::is_enabled()) {
    RECORD_FUNCTION("cdas::group_norm_mish", c10::ArrayRef<const c10::IValue>{});
    return norm_mish_forward(norm_mish_inputs(x, norm.weight, norm.bias, groups, norm.options.eps(), scale, shift, residual),
                             nullptr);
  }
  // Training (the weights take gradients): the fused training kernels. Guidance through a loaded
  // model (gradients to the plans only) keeps the ATen operations, so the planners' outputs stay
  // bit for bit those of the operations they were recorded with.
  if (cpu_float && norm.weight.requires_grad()) {
    RECORD_FUNCTION("cdas::group_norm_mish", c10::ArrayRef<const c10::IValue>{});
    // scale [B, C] (possibly one row expanded) as the fused kernels read it: [B, C] with stride C
    // (autograd functions take no undefined tensors: an absent one is passed as an empty tensor)
    const auto none = torch::empty({0}, x.options());
    const auto sc = scale.defined() ? scale.expand({x.size(0), x.size(1)}) : none;
    const auto sh = shift.defined() ? shift.expand({x.size(0), x.size(1)}) : none;
    return GroupNormMishFunction::apply(x, norm.weight, norm.bias, sc, sh, residual.defined() ? residual : none, groups,
                                        norm.options.eps());
  }
  auto h = cdas::mish(torch::group_norm(x, groups, norm.weight, norm.bias, norm.options.eps()));
  if (scale.defined()) h = h * scale.unsqueeze(2).unsqueeze(3) + shift.unsqueeze(2).unsqueeze(3);
  return residual.defined() ? h + residual : h;
}

torch::Tensor upsample_2x(torch::nn::ConvTranspose2dImpl& up, const torch::Tensor& x) {
  const auto& o = up.options;
  const auto k = o.kernel_size(), st = o.stride();
  const auto pad = c10::get<torch::ExpandingArray<2>>(o.padding());
  const bool rows_too = k->at(0) == 4;
  const bool expected = k->at(1) == 4 && st->at(1) == 2 && pad->at(1) == 1 &&
                        (rows_too ? st->at(0) == 2 && pad->at(0) == 1 : k->at(0) == 1 && st->at(0) == 1 && pad->at(0) == 0) &&
                        o.groups() == 1 && o.dilation()->at(0) == 1 && o.dilation()->at(1) == 1 &&
                        o.output_padding()->at(0) == 0 && o.output_padding()->at(1) == 0;
  if (!expected) throw std::invalid_argument("upsample_2x: expected a ConvTranspose2d with kernel 4, stride 2, padding 1");
  // Guidance through a loaded model (gradients on, the weights fixed) keeps the module's forward, so
  // the planners' outputs stay those they were recorded with; training differentiates the
  // sub-pixel form below (its weights are gathered from the module's, so their gradients flow back).
  const bool guidance = torch::GradMode::is_enabled() && !up.weight.requires_grad();
  if (guidance || !x.device().is_cpu() || x.scalar_type() != torch::kFloat32) return up.forward(x);
  RECORD_FUNCTION("cdas::upsample_2x", c10::ArrayRef<const c10::IValue>{});
  // Output 2m takes input m with kernel tap 1 and input m - 1 with tap 3; output 2m + 1 takes m + 1
  // with tap 0 and m with tap 2. As a 3-tap convolution centred on m (offsets -1, 0, +1):
  static constexpr int kTap[2][3] = {{3, 1, -1}, {-1, 2, 0}};
  const auto& W = up.weight;  // [in, out, kh, kw]
  const int64_t in = W.size(0), out = W.size(1), ph = rows_too ? 2 : 1, P = 2 * ph, th = rows_too ? 3 : 1;
  const int64_t K = W.size(2) * W.size(3);  // flat kernel taps; index K is a zero (a tap no output uses)
  std::vector<int64_t> taps;                // per (phase, row offset, column offset)
  for (int64_t pr = 0; pr < ph; ++pr)
    for (int64_t pc = 0; pc < 2; ++pc)
      for (int64_t a = 0; a < th; ++a)
        for (int64_t b = 0; b < 3; ++b) {
          const int kr = rows_too ? kTap[pr][a] : 0, kc = kTap[pc][b];
          taps.push_back(kr < 0 || kc < 0 ? K : kr * W.size(3) + kc);
        }
  const auto padded = torch::cat({W.reshape({in, out, K}), torch::zeros({in, out, 1}, W.options())}, 2);
  const auto conv_w = padded.index_select(2, torch::tensor(taps, torch::kLong))
                          .view({in, out, P, th, 3})
                          .permute({1, 2, 0, 3, 4})
                          .contiguous();
  const auto bias = up.bias.defined() ? up.bias.unsqueeze(1).expand({out, P}).reshape({out * P}) : torch::Tensor();
  auto y = cdas::conv2d(x, conv_w.view({out * P, in, th, 3}), bias, {1, 1}, {th / 2, 1});
  const int64_t B = x.size(0), H = x.size(2), Wd = x.size(3);
  if (rows_too) return torch::pixel_shuffle(y, 2);  // channel c * 4 + i * 2 + j -> (c, 2h + i, 2w + j)
  return y.view({B, out, 2, H, Wd}).permute({0, 1, 3, 4, 2}).reshape({B, out, H, 2 * Wd});
}

namespace {

Conv2dShape conv_shape(const torch::Tensor& x, const torch::Tensor& weight, std::array<int64_t, 2> stride,
                       std::array<int64_t, 2> padding) {
  Conv2dShape s;
  s.in_channels = x.size(1);
  s.out_channels = weight.size(0);
  s.height = x.size(2);
  s.width = x.size(3);
  s.kernel_h = weight.size(2);
  s.kernel_w = weight.size(3);
  s.stride_h = stride[0];
  s.stride_w = stride[1];
  s.pad_h = padding[0];
  s.pad_w = padding[1];
  return s;
}

// The direct convolution's values (no autograd).
torch::Tensor direct_conv2d(const torch::Tensor& x, const torch::Tensor& weight, const torch::Tensor& bias,
                            const Conv2dShape& s) {
  const auto xc = contiguous(x), wc = contiguous(weight);
  const auto bc = bias.defined() && bias.numel() > 0 ? contiguous(bias) : torch::Tensor();
  RECORD_FUNCTION("cdas::direct_convolution", std::vector<c10::IValue>({xc, wc}));
  auto y = torch::empty({x.size(0), s.out_channels, s.out_height(), s.out_width()}, x.options());
  const float* X = xc.data_ptr<float>();
  const float* Wt = wc.data_ptr<float>();
  const float* Bs = bc.defined() ? bc.data_ptr<float>() : nullptr;
  float* Y = y.data_ptr<float>();
  const size_t scratch = conv2d_direct_scratch(s);
  at::parallel_for(0, x.size(0), 1, [&](int64_t begin, int64_t end) {
    thread_local std::vector<float> buffer;
    if (buffer.size() < scratch) buffer.resize(scratch);
    conv2d_direct(s, X, Wt, Bs, Y, begin, end, buffer.data());
  });
  return y;
}

// Training through the direct convolution: its forward, LibTorch's convolution backward (an absent
// bias is passed as an empty tensor: autograd functions take no undefined ones).
class DirectConv2dFunction : public torch::autograd::Function<DirectConv2dFunction> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& x,
                               const torch::Tensor& weight, const torch::Tensor& bias, int64_t stride_h,
                               int64_t stride_w, int64_t pad_h, int64_t pad_w) {
    ctx->save_for_backward({x, weight});
    ctx->saved_data["stride"] = std::vector<int64_t>{stride_h, stride_w};
    ctx->saved_data["padding"] = std::vector<int64_t>{pad_h, pad_w};
    ctx->saved_data["bias"] = bias.numel() > 0;
    return direct_conv2d(x, weight, bias, conv_shape(x, weight, {stride_h, stride_w}, {pad_h, pad_w}));
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grad) {
    const auto saved = ctx->get_saved_variables();
    const auto &x = saved[0], &weight = saved[1];
    const bool has_bias = ctx->saved_data["bias"].toBool();
    const auto stride = ctx->saved_data["stride"].toIntVector(), padding = ctx->saved_data["padding"].toIntVector();
    const std::vector<int64_t> bias_sizes{weight.size(0)};
    auto [dx, dw, db] = at::convolution_backward(grad[0].contiguous(), x, weight,
                                                 has_bias ? c10::OptionalIntArrayRef(bias_sizes) : c10::nullopt, stride,
                                                 padding, {1, 1}, false, {0, 0}, 1,
                                                 {x.requires_grad(), weight.requires_grad(), has_bias});
    return {dx, dw, has_bias ? db : torch::Tensor(), torch::Tensor(), torch::Tensor(), torch::Tensor(), torch::Tensor()};
  }
};

}  // namespace

torch::Tensor conv2d(const torch::Tensor& x, const torch::Tensor& weight, const torch::Tensor& bias,
                     std::array<int64_t, 2> stride, std::array<int64_t, 2> padding) {
  const bool direct = direct_conv_enabled() && x.device().is_cpu() && x.scalar_type() == torch::kFloat32 &&
                      weight.scalar_type() == torch::kFloat32 && x.dim() == 4 && weight.dim() == 4 &&
                      x.size(1) == weight.size(1) && (!bias.defined() || bias.numel() == weight.size(0));
  const Conv2dShape s = direct ? conv_shape(x, weight, stride, padding) : Conv2dShape{};
  if (direct && s.out_height() >= 1 && s.out_width() >= 1) {
    if (!torch::GradMode::is_enabled()) return direct_conv2d(x, weight, bias, s);
    // training (the weights take gradients); guidance through a loaded model keeps LibTorch's
    if (weight.requires_grad())
      return DirectConv2dFunction::apply(x, weight, bias.defined() ? bias : torch::empty({0}, x.options()), stride[0],
                                         stride[1], padding[0], padding[1]);
  }
  return torch::conv2d(x, weight, bias, {stride[0], stride[1]}, {padding[0], padding[1]});
}

torch::Tensor conv2d_forward(torch::nn::Conv2dImpl& conv, const torch::Tensor& x) {
  const auto& o = conv.options;
  const auto* pad = c10::get_if<torch::ExpandingArray<2>>(&o.padding());
  const bool plain = pad && o.groups() == 1 && o.dilation()->at(0) == 1 && o.dilation()->at(1) == 1 &&
                     c10::get_if<torch::enumtype::kZeros>(&o.padding_mode());
  if (!plain) return conv.forward(x);
  return conv2d(x, conv.weight, conv.bias, {o.stride()->at(0), o.stride()->at(1)}, {(*pad)->at(0), (*pad)->at(1)});
}

int64_t group_count(int64_t channels, int64_t groups) {
  int64_t g = std::max<int64_t>(1, std::min(groups, channels));
  while (channels % g != 0) --g;
  return g;
}

ResidualBlockImpl::ResidualBlockImpl(const ResidualBlockOptions& o) : options(o) { reset(); }

void ResidualBlockImpl::reset() {
  const auto k = options.one_row() ? std::vector<int64_t>{1, 3} : std::vector<int64_t>{3, 3};
  const auto p = options.one_row() ? std::vector<int64_t>{0, 1} : std::vector<int64_t>{1, 1};
  conv1 = register_module("conv1", torch::nn::Conv2d(torch::nn::Conv2dOptions(options.in(), options.out(), k).padding(p)));
  conv2 = register_module("conv2", torch::nn::Conv2d(torch::nn::Conv2dOptions(options.out(), options.out(), k).padding(p)));
  norm1 = register_module("norm1", torch::nn::GroupNorm(group_count(options.out(), options.groups()), options.out()));
  norm2 = register_module("norm2", torch::nn::GroupNorm(group_count(options.out(), options.groups()), options.out()));
  film = register_module("film", FiLM(FiLMOptions(options.cond_dim(), options.out())));
  if (options.in() != options.out())
    skip = register_module("skip", torch::nn::Conv2d(torch::nn::Conv2dOptions(options.in(), options.out(), 1)));
}

// mish(norm1(conv1 x)) * scale + shift (FiLM), then mish(norm2(conv2 h)) + skip, each norm with its
// Mish, FiLM and residual as one group_norm_mish call (fused in CPU inference).
torch::Tensor ResidualBlockImpl::forward(const torch::Tensor& x, const torch::Tensor& cond) {
  return forward_activated(x, cdas::mish(cond));
}

torch::Tensor ResidualBlockImpl::forward_activated(const torch::Tensor& x, const torch::Tensor& mish_cond) {
  auto ss = film->scale_shift_of_activated(mish_cond);  // [B or 1, 2, C]: one row when the condition is shared
  if (ss.size(0) != x.size(0)) ss = ss.expand({x.size(0), -1, -1});
  auto h = group_norm_mish(conv2d_forward(*conv1, x), *norm1, ss.select(1, 0), ss.select(1, 1), {});
  return group_norm_mish(conv2d_forward(*conv2, h), *norm2, {}, {}, skip ? conv2d_forward(*skip, x) : x);
}

torch::Tensor scaled_belief(const torch::Tensor& state, double sigma) {
  auto s = state.reshape({state.size(0), state.size(1), -1});
  return torch::cat({s.select(1, 0), s.select(1, 1) / (sigma * sigma), s.narrow(1, 2, s.size(1) - 2).flatten(1)}, 1);
}

}  // namespace cdas
