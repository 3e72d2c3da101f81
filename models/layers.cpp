#include "models/layers.h"

#include <cmath>

namespace cdas {

namespace {
// n = e^x (e^x + 2) with x clamped at 20 (where tanh(softplus(x)) is 1 in float), computed in place.
torch::Tensor mish_n(const torch::Tensor& x) {
  auto e = x.clamp_max(20.0).exp_();
  auto n = e + 2.0;
  return n.mul_(e);
}

class MishFunction : public torch::autograd::Function<MishFunction> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& x) {
    ctx->save_for_backward({x});
    auto n = mish_n(x);
    auto out = x * n;
    return out.div_(n.add_(2.0));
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
  if (torch::GradMode::is_enabled() && x.requires_grad()) return MishFunction::apply(x);
  auto n = mish_n(x);
  auto out = x * n;
  return out.div_(n.add_(2.0));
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

torch::Tensor FiLMImpl::forward(const torch::Tensor& x, const torch::Tensor& cond) {
  auto ss = proj(cdas::mish(cond)).view({cond.size(0), 2, options.channels(), 1, 1});
  return ss.select(1, 0) * x + ss.select(1, 1);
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

torch::Tensor ResidualBlockImpl::forward(const torch::Tensor& x, const torch::Tensor& cond) {
  auto h = cdas::mish(norm1(conv1(x)));
  h = film(h, cond);
  h = cdas::mish(norm2(conv2(h)));
  return h + (skip ? skip(x) : x);
}

torch::Tensor scaled_belief(const torch::Tensor& state, double sigma) {
  auto s = state.reshape({state.size(0), 2, -1});
  return torch::cat({s.select(1, 0), s.select(1, 1) / (sigma * sigma)}, 1);
}

}  // namespace cdas
