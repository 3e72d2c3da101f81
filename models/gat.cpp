#include "models/gat.h"

#include <ATen/Parallel.h>
#include <ATen/record_function.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <vector>

#include "models/layers.h"
#include "models/vectorize.h"

namespace cdas {

torch::Tensor manhattan_matrix(int64_t rows, int64_t cols) {
  const int64_t n = rows * cols;
  auto idx = torch::arange(n, torch::kInt64);
  auto r = idx.div(cols, "floor"), c = idx.remainder(cols);
  return (r.unsqueeze(1) - r.unsqueeze(0)).abs() + (c.unsqueeze(1) - c.unsqueeze(0)).abs();
}

LocalGraph local_graph(const torch::Tensor& distance, int64_t radius) {
  const auto dist = distance.to(torch::kInt64).contiguous();
  const int64_t n = dist.size(0);
  const int64_t* D = dist.data_ptr<int64_t>();
  int64_t K = 0;
  for (int64_t i = 0; i < n; ++i) {
    int64_t c = 0;
    for (int64_t j = 0; j < n; ++j) c += D[i * n + j] <= radius;
    K = std::max(K, c);
  }
  LocalGraph g{torch::empty({n, K}, torch::kInt64), torch::zeros({n, K}, torch::kInt64), torch::empty({n}, torch::kInt64)};
  int64_t* nb = g.neighbors.data_ptr<int64_t>();
  int64_t* nd = g.distance.data_ptr<int64_t>();
  int64_t* cnt = g.count.data_ptr<int64_t>();
  for (int64_t i = 0; i < n; ++i) {
    int64_t c = 0;
    for (int64_t j = 0; j < n; ++j)
      if (D[i * n + j] <= radius) nb[i * K + c] = j, nd[i * K + c] = D[i * n + j], ++c;
    cnt[i] = c;
    for (int64_t k = c; k < K; ++k) nb[i * K + k] = i;
  }
  return g;
}

namespace {

// The projected nodes of one batch element, [n, C] with C = heads*d + 2*heads: the heads' features,
// then the source scores, then the destination scores.
struct NodeRows {
  const float* p;
  int64_t C, n, d, heads, head;
  const float* h(int64_t j) const { return p + j * C + head * d; }
  float src(int64_t i) const { return p[i * C + heads * d + head]; }
  float dst(int64_t j) const { return p[j * C + heads * d + heads + head]; }
};

// Eight floats as one value (GCC/Clang vector extension): lowered to whatever the clone's
// instruction set has. Loads and stores go through memcpy (no alignment assumed).
typedef float Float8 __attribute__((vector_size(32)));
__attribute__((always_inline)) inline Float8 load8(const float* p) {
  Float8 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
__attribute__((always_inline)) inline void store8(float* p, Float8 v) { std::memcpy(p, &v, sizeof v); }

// y_r = sum_j w(r, j) v_j for r < rows, w(r, j) = w[r rs + j cs], v_j = v + j vs (D floats, D a
// multiple of 8), y_r = y + r ys (overwritten). R rows at a time (R * D / 8 accumulators) so that
// the accumulators stay in registers and each loaded v_j serves R of them.
template <int D, int R = (D <= 32 ? 4 : 2)>
__attribute__((always_inline)) inline void weighted_rows(int64_t rows, int64_t n, const float* w, int64_t rs,
                                                         int64_t cs, const float* v, int64_t vs, float* y,
                                                         int64_t ys) {
  constexpr int V = D / 8;
  int64_t r = 0;
  for (; r + R <= rows; r += R) {
    Float8 acc[R][V] = {};
    const float* w0 = w + r * rs;
    for (int64_t j = 0; j < n; ++j) {
      const float* vj = v + j * vs;
      float a[R];
      for (int t = 0; t < R; ++t) a[t] = w0[t * rs + j * cs];
      for (int q = 0; q < V; ++q) {
        const Float8 x = load8(vj + 8 * q);
        for (int t = 0; t < R; ++t) acc[t][q] += a[t] * x;
      }
    }
    for (int t = 0; t < R; ++t)
      for (int q = 0; q < V; ++q) store8(y + (r + t) * ys + 8 * q, acc[t][q]);
  }
  if constexpr (R > 1)
    if (r < rows) weighted_rows<D, 1>(rows - r, n, w + r * rs, rs, cs, v, vs, y + r * ys, ys);
}

// The same for a head size without a specialisation.
inline void weighted_rows_any(int64_t d, int64_t rows, int64_t n, const float* w, int64_t rs, int64_t cs,
                              const float* v, int64_t vs, float* y, int64_t ys) {
  for (int64_t r = 0; r < rows; ++r) {
    float* yr = y + r * ys;
    for (int64_t k = 0; k < d; ++k) yr[k] = 0;
    for (int64_t j = 0; j < n; ++j) {
      const float a0 = w[r * rs + j * cs];
      const float* vj = v + j * vs;
      for (int64_t k = 0; k < d; ++k) yr[k] += a0 * vj[k];
    }
  }
}

__attribute__((always_inline)) inline void weighted_rows(int64_t d, int64_t rows, int64_t n, const float* w,
                                                         int64_t rs, int64_t cs, const float* v, int64_t vs,
                                                         float* y, int64_t ys) {
  switch (d) {
    case 8: return weighted_rows<8>(rows, n, w, rs, cs, v, vs, y, ys);
    case 16: return weighted_rows<16>(rows, n, w, rs, cs, v, vs, y, ys);
    case 32: return weighted_rows<32>(rows, n, w, rs, cs, v, vs, y, ys);
    case 64: return weighted_rows<64>(rows, n, w, rs, cs, v, vs, y, ys);
    default: return weighted_rows_any(d, rows, n, w, rs, cs, v, vs, y, ys);
  }
}

// Attention of one head over one batch element. logit_ij = leaky(src_i + dst_j) + bias_ij;
// because leaky is linear on each side of 0, exp(leaky(src_i + dst_j) - m_i) factors into
// exp(dst_j - S) or G_i exp(slope (dst_j - S)) (S = max_j dst_j, m_i = leaky(src_i + S) bounds the
// row), so the n x n weights need 2n exponentials instead of n^2, and every factor is <= 1.
// eb = exp(bias - max bias). Writes the normalised weights att [n, n] and agg rows [n, out_stride].
CDAS_VECTOR_CLONES void attention_forward(const NodeRows r, const float* eb, float slope, float* att, float* agg,
                                          int64_t out_stride, float* scratch) {
  const int64_t n = r.n;
  float* dst = scratch;
  float* F = scratch + n;
  float* f = scratch + 2 * n;
  float S = -std::numeric_limits<float>::infinity();
  for (int64_t j = 0; j < n; ++j) S = std::max(S, dst[j] = r.dst(j));
  for (int64_t j = 0; j < n; ++j) {
    F[j] = std::exp(dst[j] - S);
    f[j] = std::exp(slope * (dst[j] - S));
  }
  for (int64_t i = 0; i < n; ++i) {
    const float si = r.src(i), u = si + S;
    const float G = u > 0 ? std::exp((slope - 1.0f) * u) : 1.0f;
    float* a = att + i * n;
    const float* e = eb + i * n;
    float Z = 0;
#pragma omp simd reduction(+ : Z)
    for (int64_t j = 0; j < n; ++j) {
      const float w = e[j] * (si + dst[j] > 0 ? F[j] : G * f[j]);
      a[j] = w;
      Z += w;
    }
    const float inv = 1.0f / Z;
#pragma omp simd
    for (int64_t j = 0; j < n; ++j) a[j] *= inv;
  }
  weighted_rows(r.d, n, n, att, n, 1, r.h(0), r.C, agg + r.head * r.d, out_stride);
}

// Its backward for one head and batch element: from the gradient of the agg rows to the
// gradients of the projected nodes (features, source and destination scores: gp [n, C]) and,
// when gz is not null, of the logits (gz [n, n], for the distance bias). scratch: (2 + d + n) n floats.
CDAS_VECTOR_CLONES void attention_backward(const NodeRows r, const float* att, const float* go, int64_t out_stride,
                                           float slope, float* gp, float* gz, float* scratch) {
  const int64_t n = r.n, d = r.d, C = r.C;
  float* dst = scratch;
  float* gdst = scratch + n;
  float* ht = scratch + 2 * n;          // h transposed, [d, n]
  float* ga_all = scratch + (2 + d) * n;  // [n, n]
  for (int64_t j = 0; j < n; ++j) {
    dst[j] = r.dst(j);
    gdst[j] = 0;
    const float* hj = r.h(j);
    for (int64_t k = 0; k < d; ++k) ht[k * n + j] = hj[k];
  }
  // The features' gradient gh_j = sum_i att_ij g_i, and ga_ij = g_i . h_j for every row at once
  // (ga = G H^T as rows of weighted h-transposed rows).
  weighted_rows(d, n, n, att, 1, n, go + r.head * d, out_stride, gp + r.head * d, C);
  weighted_rows(n, n, d, go + r.head * d, out_stride, 1, ht, n, ga_all, n);
  for (int64_t i = 0; i < n; ++i) {
    const float* a = att + i * n;
    const float si = r.src(i);
    float* ga = ga_all + i * n;
    float dot = 0;
#pragma omp simd reduction(+ : dot)
    for (int64_t j = 0; j < n; ++j) dot += a[j] * ga[j];
    float gsrc = 0;
    float* gzi = gz ? gz + i * n : ga;  // without gz the logits' gradient overwrites ga in place
#pragma omp simd reduction(+ : gsrc)
    for (int64_t j = 0; j < n; ++j) {
      const float z = a[j] * (ga[j] - dot);
      const float u = si + dst[j] > 0 ? z : slope * z;
      gsrc += u;
      gdst[j] += u;
      gzi[j] = z;
    }
    gp[i * C + r.heads * d + r.head] = gsrc;
  }
  for (int64_t j = 0; j < n; ++j) gp[j * C + r.heads * d + r.heads + r.head] = gdst[j];
}

// The rows of local attention: y = sum_k a[k] h(nb[k]) over c neighbours (forward), and its
// backward for one row: ga[k] = g . h(nb[k]), gh(nb[k]) += a[k] g. D is the head size, a
// multiple of 8 held in registers; D = 0: any size (a plain loop of d).
template <int D>
__attribute__((always_inline)) inline void local_row_forward(const NodeRows& r, const int64_t* nb, int64_t c,
                                                             const float* a, float* y) {
  if constexpr (D == 0) {
    for (int64_t q = 0; q < r.d; ++q) y[q] = 0;
    for (int64_t k = 0; k < c; ++k) {
      const float* hj = r.h(nb[k]);
      for (int64_t q = 0; q < r.d; ++q) y[q] += a[k] * hj[q];
    }
  } else {
    constexpr int V = D / 8;
    Float8 acc[V] = {};
    for (int64_t k = 0; k < c; ++k) {
      const float* hj = r.h(nb[k]);
      for (int q = 0; q < V; ++q) acc[q] += a[k] * load8(hj + 8 * q);
    }
    for (int q = 0; q < V; ++q) store8(y + 8 * q, acc[q]);
  }
}

template <int D>
__attribute__((always_inline)) inline void local_row_backward(const NodeRows& r, const int64_t* nb, int64_t c,
                                                              const float* a, const float* g, float* gp, float* ga) {
  if constexpr (D == 0) {
    for (int64_t k = 0; k < c; ++k) {
      const float* hj = r.h(nb[k]);
      float* ghj = gp + nb[k] * r.C + r.head * r.d;
      float s = 0;
      for (int64_t q = 0; q < r.d; ++q) s += g[q] * hj[q], ghj[q] += a[k] * g[q];
      ga[k] = s;
    }
  } else {
    constexpr int V = D / 8;
    Float8 gv[V];
    for (int q = 0; q < V; ++q) gv[q] = load8(g + 8 * q);
    for (int64_t k = 0; k < c; ++k) {
      const float* hj = r.h(nb[k]);
      float* ghj = gp + nb[k] * r.C + r.head * D;
      Float8 dotv = {};
      for (int q = 0; q < V; ++q) {
        dotv += gv[q] * load8(hj + 8 * q);
        store8(ghj + 8 * q, load8(ghj + 8 * q) + a[k] * gv[q]);
      }
      float s = 0;
      for (int l = 0; l < 8; ++l) s += dotv[l];
      ga[k] = s;
    }
  }
}

// Local attention of one head over one batch element: row i attends to its cnt[i] neighbours
// nb[i*K + k] with logits leaky(src_i + dst_j) + bias[i*K + k]. Writes att [n, K] (0 in the
// masked entries) and the agg rows.
template <int D>
__attribute__((always_inline)) inline void local_attention_forward_d(const NodeRows r, const int64_t* nb,
                                                                     const int64_t* cnt, int64_t K, const float* bias,
                                                                     float slope, float* att, float* agg,
                                                                     int64_t out_stride, float* dst) {
  for (int64_t j = 0; j < r.n; ++j) dst[j] = r.dst(j);  // contiguous: the gathers below stay in L1
  for (int64_t i = 0; i < r.n; ++i) {
    const float si = r.src(i);
    const int64_t* ni = nb + i * K;
    const float* bi = bias + i * K;
    float* a = att + i * K;
    const int64_t c = cnt[i];
    float m = -std::numeric_limits<float>::infinity();
    for (int64_t k = 0; k < c; ++k) {
      const float u = si + dst[ni[k]];
      a[k] = (u > 0 ? u : slope * u) + bi[k];
      m = std::max(m, a[k]);
    }
    float Z = 0;
    for (int64_t k = 0; k < c; ++k) Z += a[k] = std::exp(a[k] - m);
    const float inv = 1.0f / Z;
    for (int64_t k = 0; k < c; ++k) a[k] *= inv;
    for (int64_t k = c; k < K; ++k) a[k] = 0;
    local_row_forward<D>(r, ni, c, a, agg + i * out_stride + r.head * r.d);
  }
}

// scratch: n floats.
CDAS_VECTOR_CLONES void local_attention_forward(const NodeRows r, const int64_t* nb, const int64_t* cnt, int64_t K,
                                                const float* bias, float slope, float* att, float* agg,
                                                int64_t out_stride, float* scratch) {
  switch (r.d) {
    case 8: return local_attention_forward_d<8>(r, nb, cnt, K, bias, slope, att, agg, out_stride, scratch);
    case 16: return local_attention_forward_d<16>(r, nb, cnt, K, bias, slope, att, agg, out_stride, scratch);
    case 32: return local_attention_forward_d<32>(r, nb, cnt, K, bias, slope, att, agg, out_stride, scratch);
    default: return local_attention_forward_d<0>(r, nb, cnt, K, bias, slope, att, agg, out_stride, scratch);
  }
}

// Its backward: gp [n, C] must be zeroed (the neighbours' gradients are scattered into it); gz
// [n, K] (when not null) the logits' gradient, for the bias.
template <int D>
__attribute__((always_inline)) inline void local_attention_backward_d(const NodeRows r, const int64_t* nb,
                                                                      const int64_t* cnt, int64_t K, const float* att,
                                                                      const float* go, int64_t out_stride, float slope,
                                                                      float* gp, float* gz, float* scratch) {
  const int64_t C = r.C;
  float* dst = scratch;       // the destination scores, contiguous
  float* gdst = scratch + r.n;  // their gradients, added to gp at the end
  for (int64_t j = 0; j < r.n; ++j) dst[j] = r.dst(j), gdst[j] = 0;
  float ga[1024];  // K <= 1024 is checked by the caller
  for (int64_t i = 0; i < r.n; ++i) {
    const float si = r.src(i);
    const int64_t* ni = nb + i * K;
    const float* a = att + i * K;
    const int64_t c = cnt[i];
    local_row_backward<D>(r, ni, c, a, go + i * out_stride + r.head * r.d, gp, ga);
    float dot = 0;
    for (int64_t k = 0; k < c; ++k) dot += a[k] * ga[k];
    float gsrc = 0;
    for (int64_t k = 0; k < c; ++k) {
      const float z = a[k] * (ga[k] - dot);
      const float u = si + dst[ni[k]] > 0 ? z : slope * z;
      gsrc += u;
      gdst[ni[k]] += u;
      if (gz) gz[i * K + k] = z;
    }
    if (gz)
      for (int64_t k = c; k < K; ++k) gz[i * K + k] = 0;
    gp[i * C + r.heads * r.d + r.head] += gsrc;
  }
  for (int64_t j = 0; j < r.n; ++j) gp[j * C + r.heads * r.d + r.heads + r.head] += gdst[j];
}

// scratch: 2n floats.
CDAS_VECTOR_CLONES void local_attention_backward(const NodeRows r, const int64_t* nb, const int64_t* cnt, int64_t K,
                                                 const float* att, const float* go, int64_t out_stride, float slope,
                                                 float* gp, float* gz, float* scratch) {
  switch (r.d) {
    case 8: return local_attention_backward_d<8>(r, nb, cnt, K, att, go, out_stride, slope, gp, gz, scratch);
    case 16: return local_attention_backward_d<16>(r, nb, cnt, K, att, go, out_stride, slope, gp, gz, scratch);
    case 32: return local_attention_backward_d<32>(r, nb, cnt, K, att, go, out_stride, slope, gp, gz, scratch);
    default: return local_attention_backward_d<0>(r, nb, cnt, K, att, go, out_stride, slope, gp, gz, scratch);
  }
}

// Runs fn(b, hd, scratch) for every (batch element, head) pair, split over the threads; each task
// gets scratch_floats floats of its own.
template <class Fn>
void for_each_element_head(int64_t B, int64_t heads, int64_t scratch_floats, const Fn& fn) {
  at::parallel_for(0, B * heads, 1, [&](int64_t begin, int64_t end) {
    std::vector<float> scratch(static_cast<size_t>(scratch_floats));
    for (int64_t bh = begin; bh < end; ++bh) fn(bh / heads, bh % heads, scratch.data());
  });
}

// proj [B, n, C], bias [heads, n, K] (gathered at the neighbours) -> agg [B, n, heads*d].
class LocalAttentionFunction : public torch::autograd::Function<LocalAttentionFunction> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& proj_in,
                               const torch::Tensor& bias_in, const torch::Tensor& neighbors,
                               const torch::Tensor& count, int64_t heads, double slope) {
    RECORD_FUNCTION("cdas::local_attention", c10::ArrayRef<const c10::IValue>{});
    const auto proj = proj_in.contiguous();
    const auto bias = bias_in.contiguous();
    const int64_t B = proj.size(0), n = proj.size(1), C = proj.size(2), d = (C - 2 * heads) / heads;
    const int64_t K = neighbors.size(1);
    auto att = torch::empty({B, heads, n, K}, proj.options());
    auto agg = torch::empty({B, n, heads * d}, proj.options());
    const float* P = proj.data_ptr<float>();
    const float* E = bias.data_ptr<float>();
    const int64_t* NB = neighbors.data_ptr<int64_t>();
    const int64_t* CNT = count.data_ptr<int64_t>();
    float* A = att.data_ptr<float>();
    float* O = agg.data_ptr<float>();
    for_each_element_head(B, heads, n, [&](int64_t b, int64_t hd, float* scratch) {
      local_attention_forward(NodeRows{P + b * n * C, C, n, d, heads, hd}, NB, CNT, K, E + hd * n * K,
                              static_cast<float>(slope), A + (b * heads + hd) * n * K, O + b * n * heads * d,
                              heads * d, scratch);
    });
    ctx->save_for_backward({proj, att, neighbors, count});
    ctx->saved_data["heads"] = heads;
    ctx->saved_data["slope"] = slope;
    return agg;
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const auto saved = ctx->get_saved_variables();
    const auto &proj = saved[0], &att = saved[1], &neighbors = saved[2], &count = saved[3];
    const int64_t heads = ctx->saved_data["heads"].toInt();
    const float slope = static_cast<float>(ctx->saved_data["slope"].toDouble());
    const int64_t B = proj.size(0), n = proj.size(1), C = proj.size(2), d = (C - 2 * heads) / heads;
    const int64_t K = neighbors.size(1);
    const auto go = grads[0].contiguous();
    auto gp = torch::zeros_like(proj);
    torch::Tensor gz;
    if (ctx->needs_input_grad(1)) gz = torch::empty({B, heads, n, K}, proj.options());
    const float* P = proj.data_ptr<float>();
    const float* A = att.data_ptr<float>();
    const float* G = go.data_ptr<float>();
    const int64_t* NB = neighbors.data_ptr<int64_t>();
    const int64_t* CNT = count.data_ptr<int64_t>();
    float* GP = gp.data_ptr<float>();
    float* GZ = gz.defined() ? gz.data_ptr<float>() : nullptr;
    // Each head scatters into its own columns of gp, so (element, head) tasks never write the same float.
    for_each_element_head(B, heads, 2 * n, [&](int64_t b, int64_t hd, float* scratch) {
      const int64_t bh = b * heads + hd;
      local_attention_backward(NodeRows{P + b * n * C, C, n, d, heads, hd}, NB, CNT, K, A + bh * n * K,
                               G + b * n * heads * d, heads * d, slope, GP + b * n * C,
                               GZ ? GZ + bh * n * K : nullptr, scratch);
    });
    return {gp, gz.defined() ? gz.sum(0) : torch::Tensor(), torch::Tensor(), torch::Tensor(), torch::Tensor(),
            torch::Tensor()};
  }
};

// proj [B, n, C], bias [heads, n, n] -> agg [B, n, heads*d], with its own backward.
class GraphAttentionFunction : public torch::autograd::Function<GraphAttentionFunction> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& proj_in,
                               const torch::Tensor& bias_in, int64_t heads, double slope) {
    RECORD_FUNCTION("cdas::graph_attention", c10::ArrayRef<const c10::IValue>{});
    const auto proj = proj_in.contiguous();
    const auto bias = bias_in.contiguous();
    const int64_t B = proj.size(0), n = proj.size(1), C = proj.size(2), d = (C - 2 * heads) / heads;
    const auto eb = (bias - std::get<0>(bias.view({heads, -1}).max(1)).view({heads, 1, 1})).exp().contiguous();
    auto att = torch::empty({B, heads, n, n}, proj.options());
    auto agg = torch::empty({B, n, heads * d}, proj.options());
    const float* P = proj.data_ptr<float>();
    const float* E = eb.data_ptr<float>();
    float* A = att.data_ptr<float>();
    float* O = agg.data_ptr<float>();
    for_each_element_head(B, heads, 3 * n, [&](int64_t b, int64_t hd, float* scratch) {
      attention_forward(NodeRows{P + b * n * C, C, n, d, heads, hd}, E + hd * n * n, static_cast<float>(slope),
                        A + (b * heads + hd) * n * n, O + b * n * heads * d, heads * d, scratch);
    });
    ctx->save_for_backward({proj, att});
    ctx->saved_data["heads"] = heads;
    ctx->saved_data["slope"] = slope;
    return agg;
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const auto saved = ctx->get_saved_variables();
    const auto& proj = saved[0];
    const auto& att = saved[1];
    const int64_t heads = ctx->saved_data["heads"].toInt();
    const float slope = static_cast<float>(ctx->saved_data["slope"].toDouble());
    const int64_t B = proj.size(0), n = proj.size(1), C = proj.size(2), d = (C - 2 * heads) / heads;
    const auto go = grads[0].contiguous();
    auto gp = torch::empty_like(proj);  // every entry is written
    torch::Tensor gz;
    if (ctx->needs_input_grad(1)) gz = torch::empty({B, heads, n, n}, proj.options());
    const float* P = proj.data_ptr<float>();
    const float* A = att.data_ptr<float>();
    const float* G = go.data_ptr<float>();
    float* GP = gp.data_ptr<float>();
    float* GZ = gz.defined() ? gz.data_ptr<float>() : nullptr;
    for_each_element_head(B, heads, (2 + d + n) * n, [&](int64_t b, int64_t hd, float* scratch) {
      const int64_t bh = b * heads + hd;
      attention_backward(NodeRows{P + b * n * C, C, n, d, heads, hd}, A + bh * n * n, G + b * n * heads * d,
                         heads * d, slope, GP + b * n * C, GZ ? GZ + bh * n * n : nullptr, scratch);
    });
    return {gp, gz.defined() ? gz.sum(0) : torch::Tensor(), torch::Tensor(), torch::Tensor()};
  }
};

}  // namespace

namespace {
// The node projection and both attention scores in one product over all B*n nodes: the score
// a_h . (W_h x) is the row a_h^T W_h of an extended weight. x [B, n, in] -> [B, n, out + 2 heads].
torch::Tensor project_nodes(const GraphAttentionImpl& m, const torch::Tensor& x) {
  const int64_t B = x.size(0), n = x.size(1), Hh = m.options.heads(), out = m.options.out(), in = m.options.in();
  const auto Wh = m.proj->weight.view({Hh, out / Hh, in});
  const auto weights =
      torch::cat({m.proj->weight, (m.att_src.unsqueeze(2) * Wh).sum(1), (m.att_dst.unsqueeze(2) * Wh).sum(1)}, 0);
  return torch::mm(x.reshape({B * n, in}), weights.t()).view({B, n, out + 2 * Hh});
}
}  // namespace

GraphAttentionImpl::GraphAttentionImpl(const GraphAttentionOptions& o) : options(o) { reset(); }

void GraphAttentionImpl::reset() {
  if (options.out() % options.heads() != 0)
    throw std::invalid_argument("GraphAttention: out (" + std::to_string(options.out()) +
                                ") must be divisible by heads (" + std::to_string(options.heads()) + ")");
  const int64_t d = options.out() / options.heads();
  proj = register_module("proj", torch::nn::Linear(torch::nn::LinearOptions(options.in(), options.out()).bias(false)));
  att_src = register_parameter("att_src", torch::randn({options.heads(), d}) / std::sqrt(double(d)));
  att_dst = register_parameter("att_dst", torch::randn({options.heads(), d}) / std::sqrt(double(d)));
  // Start with a mild preference for nearby cells; learned from there.
  auto bias = -0.1 * torch::arange(options.distances(), torch::kFloat32).unsqueeze(0).repeat({options.heads(), 1});
  distance_bias = register_parameter("distance_bias", bias);
  if (options.in() != options.out())
    residual = register_module("residual", torch::nn::Linear(torch::nn::LinearOptions(options.in(), options.out()).bias(false)));
}

torch::Tensor GraphAttentionImpl::forward(const torch::Tensor& x, const torch::Tensor& distance) {
  const int64_t B = x.size(0), n = x.size(1), Hh = options.heads(), out = options.out(), d = out / Hh;
  const auto nodes = project_nodes(*this, x);
  const auto bias = distance_bias.index_select(1, distance.reshape({-1})).view({Hh, n, n});
  torch::Tensor agg;
  if (x.is_cpu() && x.scalar_type() == torch::kFloat32 && !reference_path) {
    agg = GraphAttentionFunction::apply(nodes, bias, Hh, options.negative_slope());
  } else {
    // Heads-first [B, heads, n, d] so that the n x n logits and the aggregation are batched products.
    auto h = nodes.narrow(2, 0, out).view({B, n, Hh, d}).permute({0, 2, 1, 3}).contiguous();
    auto s_src = nodes.narrow(2, out, Hh).permute({0, 2, 1}).contiguous().unsqueeze(3);       // [B, heads, n, 1]
    auto s_dst = nodes.narrow(2, out + Hh, Hh).permute({0, 2, 1}).contiguous().unsqueeze(2);  // [B, heads, 1, n]
    auto att = torch::softmax(torch::leaky_relu(s_src + s_dst, options.negative_slope()) + bias, -1);
    agg = torch::matmul(att, h).transpose(1, 2).reshape({B, n, out});  // [B, n, heads*d]
  }
  auto skip = residual ? residual(x) : x;
  return torch::elu(agg) + skip;
}

torch::Tensor GraphAttentionImpl::forward(const torch::Tensor& x, const LocalGraph& graph) {
  const int64_t B = x.size(0), n = x.size(1), Hh = options.heads(), out = options.out(), d = out / Hh;
  const int64_t K = graph.width();
  if (graph.neighbors.size(0) != n)
    throw std::invalid_argument("GraphAttention: a local graph of " + std::to_string(graph.neighbors.size(0)) +
                                " cells for " + std::to_string(n) + " nodes");
  if (K > 1024) throw std::invalid_argument("GraphAttention: local attention over more than 1024 neighbours; use the dense form");
  const auto nodes = project_nodes(*this, x);
  const auto bias = distance_bias.index_select(1, graph.distance.reshape({-1})).view({Hh, n, K});
  torch::Tensor agg;
  if (x.is_cpu() && x.scalar_type() == torch::kFloat32 && !reference_path) {
    agg = LocalAttentionFunction::apply(nodes, bias, graph.neighbors, graph.count, Hh, options.negative_slope());
  } else {
    const auto nb = graph.neighbors.to(x.device()).reshape({-1});
    auto h = nodes.narrow(2, 0, out).view({B, n, Hh, d}).index_select(1, nb).view({B, n, K, Hh, d});
    auto s_src = nodes.narrow(2, out, Hh).unsqueeze(2);                                           // [B, n, 1, heads]
    auto s_dst = nodes.narrow(2, out + Hh, Hh).index_select(1, nb).view({B, n, K, Hh});        // [B, n, K, heads]
    const auto masked = (torch::arange(K, graph.count.options()).unsqueeze(0) >= graph.count.unsqueeze(1))
                            .to(x.device()).view({1, n, K, 1});
    auto logits = torch::leaky_relu(s_src + s_dst, options.negative_slope()) + bias.to(x.device()).permute({1, 2, 0}).unsqueeze(0);
    auto att = torch::softmax(logits.masked_fill(masked, -std::numeric_limits<float>::infinity()), 2);  // [B, n, K, heads]
    agg = (att.unsqueeze(4) * h).sum(2).reshape({B, n, out});
  }
  auto skip = residual ? residual(x) : x;
  return torch::elu(agg) + skip;
}

GatScorerImpl::GatScorerImpl(const GatOptions& o) : options(o) { reset(); }

void GatScorerImpl::reset() {
  const int64_t features = options.horizon() + (options.use_state() ? 2 + options.extra_state_channels() : 0) + 1;
  const int64_t distances = options.rows() + options.cols() - 1;
  step_embedding = register_module("step_embedding", torch::nn::Embedding(options.diffusion_steps() + 1, 1));
  input = register_module("input", torch::nn::Linear(features, options.dim()));
  layers = register_module("layers", torch::nn::ModuleList());
  for (int64_t l = 0; l < options.layers(); ++l)
    layers->push_back(GraphAttention(GraphAttentionOptions(options.dim(), options.dim(), options.heads(), distances)));
  head1 = register_module("head1", torch::nn::Linear(2 * options.dim(), options.dim()));
  head2 = register_module("head2", torch::nn::Linear(options.dim(), 1));
  distance = register_buffer("distance", manhattan_matrix(options.rows(), options.cols()));
  target_mean = register_buffer("target_mean", torch::zeros({1}));
  target_std = register_buffer("target_std", torch::ones({1}));
  // Not a buffer: derived from `distance`, so checkpoints of either form hold the same tensors.
  local = options.radius() > 0 && options.radius() < distances - 1 ? local_graph(distance, options.radius()) : LocalGraph{};
}

torch::Tensor GatScorerImpl::node_features(const torch::Tensor& state, const torch::Tensor& x, const torch::Tensor& t) {
  const int64_t B = x.size(0), n = options.rows() * options.cols();
  std::vector<torch::Tensor> parts{x.reshape({B, options.horizon(), n}).transpose(1, 2)};  // [B, n, H]
  if (options.use_state()) {
    const int64_t extra = options.extra_state_channels();
    auto s = state.reshape({B, 2 + extra, n});
    parts.push_back(s.select(1, 0).unsqueeze(2));
    parts.push_back((s.select(1, 1) / (options.sigma() * options.sigma())).unsqueeze(2));
    if (extra > 0) parts.push_back(s.narrow(1, 2, extra).transpose(1, 2));
  }
  auto steps = t.to(torch::kInt64).clamp(0, options.diffusion_steps());
  parts.push_back(step_embedding(steps).view({B, 1, 1}).expand({B, n, 1}));
  return torch::cat(parts, 2);
}

torch::Tensor GatScorerImpl::forward_nodes(const torch::Tensor& features, const torch::Tensor& dist) {
  const int64_t B = features.size(0), n = features.size(1);
  auto h = input(features.reshape({B * n, features.size(2)})).view({B, n, options.dim()});
  if (is_local()) {
    const LocalGraph graph = dist.is_same(distance) ? local : local_graph(dist, options.radius());
    for (const auto& layer : *layers) h = layer->as<GraphAttention>()->forward(h, graph);
  } else {
    for (const auto& layer : *layers) h = layer->as<GraphAttention>()->forward(h, dist);
  }
  auto pooled = torch::cat({h.mean(1), std::get<0>(h.max(1))}, 1);
  return head2(cdas::mish(head1(pooled))).squeeze(1) * target_std + target_mean;
}

torch::Tensor GatScorerImpl::forward(const torch::Tensor& state, const torch::Tensor& x, const torch::Tensor& t) {
  return forward_nodes(node_features(state, x, t), distance);
}

}  // namespace cdas
