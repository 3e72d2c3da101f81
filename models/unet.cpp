#include "models/unet.h"

#include <stdexcept>
#include <string>

namespace cdas {

namespace {
bool one_row(const UNet2dOptions& o) { return o.rows() == 1; }

bool broadcast_rows(const torch::Tensor& a) { return a.size(0) > 1 && a.stride(0) == 0; }

// FiLM condition [time embedding, encoded belief]. Within one planner decision every plan has the
// same belief and step, and the sampler passes them broadcast along the batch (stride 0): the
// condition is then computed once, [1, cond], and the blocks broadcast it.
torch::Tensor film_condition(TimeEmbedding& time, StateEncoder& encoder, const torch::Tensor& state,
                             const torch::Tensor& t) {
  if (broadcast_rows(state) && broadcast_rows(t))
    return torch::cat({time(t.narrow(0, 0, 1)), encoder(state.narrow(0, 0, 1))}, 1);
  return torch::cat({time(t), encoder(state)}, 1);
}

// Without gradients every block's FiLM takes mish(cond) computed once (the same values); with them
// each block computes its own, so that training's gradients sum as they always have.
struct FilmInput {
  explicit FilmInput(const torch::Tensor& c) : cond(c) {
    if (!torch::GradMode::is_enabled()) activated = cdas::mish(c);
  }
  torch::Tensor block(ResidualBlockImpl& b, const torch::Tensor& h) const {
    return activated.defined() ? b.forward_activated(h, activated) : b.forward(h, cond);
  }
  torch::Tensor cond, activated;
};

torch::nn::AnyModule downsample(int64_t ch, bool row) {
  auto opt = row ? torch::nn::Conv2dOptions(ch, ch, {1, 3}).stride({1, 2}).padding({0, 1})
                 : torch::nn::Conv2dOptions(ch, ch, 3).stride(2).padding(1);
  return torch::nn::AnyModule(torch::nn::Conv2d(opt));
}

torch::nn::AnyModule upsample(int64_t in, int64_t out, bool row) {
  auto opt = row ? torch::nn::ConvTranspose2dOptions(in, out, {1, 4}).stride({1, 2}).padding({0, 1})
                 : torch::nn::ConvTranspose2dOptions(in, out, 4).stride(2).padding(1);
  return torch::nn::AnyModule(torch::nn::ConvTranspose2d(opt));
}
}  // namespace

void check_unet_grid(const UNet2dOptions& o) {
  const int64_t halvings = static_cast<int64_t>(o.multipliers().size()) - 1;
  const int64_t f = int64_t(1) << halvings;
  const bool rows_ok = o.rows() == 1 || o.rows() % f == 0;
  if (!rows_ok || o.cols() % f != 0)
    throw std::invalid_argument("U-Net with " + std::to_string(o.multipliers().size()) + " levels halves the grid " +
                                std::to_string(halvings) + " times, so rows (unless 1) and cols must be divisible by " +
                                std::to_string(f) + "; got " + std::to_string(o.rows()) + "x" +
                                std::to_string(o.cols()) + " (use fewer model.unet.multipliers)");
  if (o.horizon() < 1) throw std::invalid_argument("U-Net horizon must be at least 1");
}

StateEncoderImpl::StateEncoderImpl(int64_t c, int64_t d, double s, int64_t k) : cells(c), dim(d), channels(k), sigma(s) {
  reset();
}

void StateEncoderImpl::reset() {
  fc1 = register_module("fc1", torch::nn::Linear(channels * cells, 2 * dim));
  fc2 = register_module("fc2", torch::nn::Linear(2 * dim, dim));
}

torch::Tensor StateEncoderImpl::forward(const torch::Tensor& state) {
  return fc2(cdas::mish(fc1(scaled_belief(state, sigma))));
}

UNet2dImpl::UNet2dImpl(const UNet2dOptions& o) : options(o) { reset(); }

void UNet2dImpl::reset() {
  check_unet_grid(options);
  const bool row = one_row(options);
  const int64_t cond = options.time_dim() + options.state_dim();
  time = register_module("time", TimeEmbedding(TimeEmbeddingOptions(options.time_dim())));
  state_encoder = register_module("state_encoder", StateEncoder(options.rows() * options.cols(), options.state_dim(),
                                                                options.sigma(), 2 + options.extra_state_channels()));
  down_blocks = register_module("down_blocks", torch::nn::ModuleList());
  down_samples = register_module("down_samples", torch::nn::ModuleList());
  mid = register_module("mid", torch::nn::ModuleList());
  up_blocks = register_module("up_blocks", torch::nn::ModuleList());
  up_samples = register_module("up_samples", torch::nn::ModuleList());
  std::vector<int64_t> ch;
  for (auto m : options.multipliers()) ch.push_back(options.width() * m);
  const auto L = static_cast<int64_t>(ch.size());
  auto block = [&](int64_t in, int64_t out) {
    return ResidualBlock(ResidualBlockOptions(in, out, cond).groups(options.groups()).one_row(row));
  };
  int64_t in = options.horizon() * options.frame_channels() + options.extra_state_channels();
  for (int64_t i = 0; i < L; ++i) {
    down_blocks->push_back(block(in, ch[size_t(i)]));
    down_blocks->push_back(block(ch[size_t(i)], ch[size_t(i)]));
    if (i + 1 < L) down_samples->push_back(downsample(ch[size_t(i)], row).ptr());
    in = ch[size_t(i)];
  }
  mid->push_back(block(ch.back(), ch.back()));
  mid->push_back(block(ch.back(), ch.back()));
  for (int64_t i = L - 1; i >= 0; --i) {
    up_blocks->push_back(block(2 * ch[size_t(i)], ch[size_t(i)]));
    up_blocks->push_back(block(ch[size_t(i)], ch[size_t(i)]));
    if (i > 0) up_samples->push_back(upsample(ch[size_t(i)], ch[size_t(i - 1)], row).ptr());
  }
  const auto k = row ? std::vector<int64_t>{1, 3} : std::vector<int64_t>{3, 3};
  const auto p = row ? std::vector<int64_t>{0, 1} : std::vector<int64_t>{1, 1};
  final_conv = register_module("final_conv", torch::nn::Conv2d(torch::nn::Conv2dOptions(ch[0], ch[0], k).padding(p)));
  final_norm = register_module("final_norm", torch::nn::GroupNorm(group_count(ch[0], options.groups()), ch[0]));
  out_conv = register_module("out_conv", torch::nn::Conv2d(torch::nn::Conv2dOptions(ch[0], options.horizon() * options.frame_channels(), 1)));
}

torch::Tensor UNet2dImpl::forward(const torch::Tensor& state, const torch::Tensor& x, const torch::Tensor& t) {
  const FilmInput film(film_condition(time, state_encoder, state, t));
  const auto L = static_cast<int64_t>(options.multipliers().size());
  std::vector<torch::Tensor> skips;
  const int64_t extra = options.extra_state_channels();
  auto h = extra > 0 ? torch::cat({x, state.narrow(1, 2, extra).expand({x.size(0), extra, x.size(2), x.size(3)})}, 1) : x;
  for (int64_t i = 0; i < L; ++i) {
    h = film.block(*down_blocks[size_t(2 * i)]->as<ResidualBlock>(), h);
    h = film.block(*down_blocks[size_t(2 * i + 1)]->as<ResidualBlock>(), h);
    skips.push_back(h);
    if (i + 1 < L) h = conv2d_forward(*down_samples[size_t(i)]->as<torch::nn::Conv2d>(), h);
  }
  h = film.block(*mid[0]->as<ResidualBlock>(), h);
  h = film.block(*mid[1]->as<ResidualBlock>(), h);
  for (int64_t j = 0; j < L; ++j) {
    const int64_t i = L - 1 - j;
    h = torch::cat({h, skips[size_t(i)]}, 1);
    h = film.block(*up_blocks[size_t(2 * j)]->as<ResidualBlock>(), h);
    h = film.block(*up_blocks[size_t(2 * j + 1)]->as<ResidualBlock>(), h);
    if (i > 0) h = upsample_2x(*up_samples[size_t(j)]->as<torch::nn::ConvTranspose2d>(), h);
  }
  return conv2d_forward(*out_conv, group_norm_mish(conv2d_forward(*final_conv, h), *final_norm, {}, {}, {}));
}

UNetReturnImpl::UNetReturnImpl(const UNetReturnOptions& o) : options(o) { reset(); }

void UNetReturnImpl::reset() {
  const UNet2dOptions& u = options.unet();
  check_unet_grid(u);
  const bool row = one_row(u);
  const int64_t cond = u.time_dim() + u.state_dim();
  time = register_module("time", TimeEmbedding(TimeEmbeddingOptions(u.time_dim())));
  state_encoder = register_module("state_encoder", StateEncoder(u.rows() * u.cols(), u.state_dim(), u.sigma()));
  blocks = register_module("blocks", torch::nn::ModuleList());
  samples = register_module("samples", torch::nn::ModuleList());
  int64_t in = u.horizon() * u.frame_channels();
  const auto L = static_cast<int64_t>(u.multipliers().size());
  int64_t last = in;
  for (int64_t i = 0; i < L; ++i) {
    const int64_t c = u.width() * u.multipliers()[size_t(i)];
    blocks->push_back(ResidualBlock(ResidualBlockOptions(in, c, cond).groups(u.groups()).one_row(row)));
    blocks->push_back(ResidualBlock(ResidualBlockOptions(c, c, cond).groups(u.groups()).one_row(row)));
    if (i + 1 < L) samples->push_back(downsample(c, row).ptr());
    in = last = c;
  }
  head1 = register_module("head1", torch::nn::Linear(last + cond, last));
  head2 = register_module("head2", torch::nn::Linear(last, 1));
  target_mean = register_buffer("target_mean", torch::zeros({1}));
  target_std = register_buffer("target_std", torch::ones({1}));
}

torch::Tensor UNetReturnImpl::forward(const torch::Tensor& state, const torch::Tensor& x, const torch::Tensor& t) {
  const FilmInput film(film_condition(time, state_encoder, state, t));
  const auto& cond = film.cond;
  const auto L = static_cast<int64_t>(options.unet().multipliers().size());
  auto h = x;
  for (int64_t i = 0; i < L; ++i) {
    h = film.block(*blocks[size_t(2 * i)]->as<ResidualBlock>(), h);
    h = film.block(*blocks[size_t(2 * i + 1)]->as<ResidualBlock>(), h);
    if (i + 1 < L) h = conv2d_forward(*samples[size_t(i)]->as<torch::nn::Conv2d>(), h);
  }
  auto pooled = h.mean({2, 3});
  auto out = head2(cdas::mish(head1(torch::cat({pooled, cond.expand({pooled.size(0), -1})}, 1)))).squeeze(1);
  return out * target_std + target_mean;
}

}  // namespace cdas
