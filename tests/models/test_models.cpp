#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <fstream>
#include <numeric>

#include "models/direct_conv.h"
#include "models/factory.h"
#include "tiny_models.h"
#include "models/gat.h"
#include "models/layers.h"
#include "models/schedule.h"
#include "models/unet.h"
#include "policies/gain_maps.h"

using namespace cdas;
namespace fs = std::filesystem;

namespace {

ModelSpec small_spec(const std::string& family, const std::string& arch, int rows, int cols, int H) {
  return test_util::tiny_spec(family, arch, rows, cols, H, /*gat_layers=*/2);
}

void expect_all_gradients(const PlanModel& m) {
  for (const auto& p : m.module->named_parameters()) {
    ASSERT_TRUE(p.value().grad().defined()) << p.key();
    EXPECT_GT(p.value().grad().abs().sum().item<double>(), 0.0) << p.key() << " got no gradient";
  }
}

// The fused CPU kernel of a graph-attention layer against its ATen reference path: the outputs,
// and the gradients of the input and of every parameter, for inputs of the given scale.
void expect_fused_equals_reference(GraphAttention& layer, const std::function<torch::Tensor(const torch::Tensor&)>& forward,
                                   int64_t n, int64_t width, double scale, const std::string& what) {
  auto x = (scale * torch::randn({5, n, width})).requires_grad_(true);
  const auto w = torch::randn({5, n, width});
  std::vector<torch::Tensor> grads[2], outs;
  for (bool reference : {false, true}) {
    layer->reference_path = reference;
    layer->zero_grad();
    auto y = forward(x);
    outs.push_back(y.detach());
    auto gx = torch::autograd::grad({(y * w).sum()}, {x}, {}, /*retain_graph=*/true)[0];
    (y * w).sum().backward();
    grads[reference].push_back(gx);
    for (const auto& p : layer->parameters()) grads[reference].push_back(p.grad().clone());
  }
  layer->reference_path = false;
  const std::string where = what + " scale " + std::to_string(scale);
  EXPECT_TRUE(outs[0].isfinite().all().item<bool>()) << where;
  EXPECT_TRUE(torch::allclose(outs[0], outs[1], 1e-4, 1e-4 * scale)) << where;
  for (size_t i = 0; i < grads[0].size(); ++i)
    EXPECT_TRUE(torch::allclose(grads[0][i], grads[1][i], 1e-3, 1e-3 * scale))
        << where << " gradient " << i << ": max difference " << (grads[0][i] - grads[1][i]).abs().max().item<float>();
}

}  // namespace

TEST(Models, ShapesAndGradientsOnEveryGrid) {
  torch::manual_seed(0);
  for (auto [rows, cols] : {std::pair{1, 16}, std::pair{8, 8}, std::pair{16, 16}}) {
    const int H = 6, B = 3;
    auto state = torch::rand({B, 2, rows, cols});
    auto x = torch::randn({B, H, rows, cols});
    auto t = torch::tensor({0.0f, 3.0f, 15.0f});
    for (auto [family, arch] : {std::pair{"trajectory", "unet"}, std::pair{"return", "unet"}, std::pair{"return", "gat"},
                                std::pair{"distance", "gat"}}) {
      PlanModel m = make_model(small_spec(family, arch, rows, cols, H));
      auto out = m.forward(state, x, t);
      if (std::string(family) == "trajectory")
        EXPECT_EQ(out.sizes(), x.sizes()) << rows << "x" << cols;
      else
        EXPECT_EQ(out.sizes(), (std::vector<int64_t>{B})) << family << " " << arch;
      (out * torch::randn_like(out)).sum().backward();
      expect_all_gradients(m);
    }
  }
}

// min_parameters bounds the built model from below (what lets a loader refuse a spec before
// building it), and is not so loose that it misses a spec many times its file's size.
TEST(Models, MinParametersIsALowerBoundWithinAFactorOfThree) {
  auto count = [](const PlanModel& m) {
    double n = 0;
    for (const auto& p : m.module->parameters()) n += static_cast<double>(p.numel());
    for (const auto& b : m.module->buffers()) n += static_cast<double>(b.numel());
    return n;
  };
  std::vector<ModelSpec> specs;
  for (auto [family, arch] : {std::pair<const char*, const char*>{"trajectory", "unet"}, {"return", "unet"},
                              {"return", "gat"}, {"distance", "gat"}, {"diffuser", "unet"}})
    for (auto [rows, cols] : {std::pair<int, int>{1, 16}, {8, 8}}) {
      ModelSpec s = small_spec(family, arch, rows, cols, 4);
      if (std::string(family) == "diffuser") s.frame_channels = 3;
      specs.push_back(s);
      s.unet.width = 32;
      s.unet.multipliers = {1, 2, 4};
      s.gat.dim = 32;
      s.gat.heads = 4;
      specs.push_back(s);
    }
  for (auto [rows, cols] : {std::pair<int, int>{1, 16}, {8, 8}}) {
    ModelSpec position = small_spec("trajectory", "unet", rows, cols, 4);
    position.state = "belief_position";
    specs.push_back(position);
  }
  ModelSpec iql = small_spec("iql", "mlp", 8, 8, 4);
  iql.actions = 256;
  iql.mlp = {64, 64};
  specs.push_back(iql);
  for (const ModelSpec& s : specs) {
    const double built = count(make_model(s));
    EXPECT_LE(s.min_parameters(), built) << s.to_json();
    EXPECT_GE(3 * s.min_parameters(), built) << s.to_json();
  }
}

TEST(Models, GridsThatCannotBeHalvedAreRefused) {
  try {
    make_model(small_spec("trajectory", "unet", 7, 7, 4));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("divisible by 2"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(make_model(small_spec("trajectory", "unet", 1, 10, 4)));  // 10 -> 5 with one halving
}

TEST(Models, GatIsPermutationEquivariantWithItsDistances) {
  torch::manual_seed(1);
  for (const char* family : {"return", "distance"}) {
    PlanModel m = make_model(small_spec(family, "gat", 4, 4, 5));
    auto* gat = dynamic_cast<GatScorerImpl*>(m.module.get());
    ASSERT_NE(gat, nullptr);
    auto state = torch::rand({2, 2, 4, 4});
    auto x = torch::randn({2, 5, 4, 4});
    auto t = torch::zeros({2});
    auto features = gat->node_features(state, x, t);
    auto perm = torch::randperm(16, torch::kInt64);
    auto permuted = features.index_select(1, perm);
    auto dist = gat->distance.index_select(0, perm).index_select(1, perm);
    auto a = gat->forward_nodes(features, gat->distance);
    auto b = gat->forward_nodes(permuted, dist);
    EXPECT_TRUE(torch::allclose(a, b, 1e-5, 1e-5)) << a << b;
    // Without permuting the distances the output changes: the bias is used.
    auto c = gat->forward_nodes(permuted, gat->distance);
    EXPECT_FALSE(torch::allclose(a, c, 1e-5, 1e-5));
  }
}

TEST(Models, FusedGraphAttentionEqualsTheReferenceOperations) {
  torch::manual_seed(3);
  // (rows, cols, out, heads): head sizes 16, 8, 32 (specialised kernels) and 6 (the generic loop)
  for (auto [rows, cols, out, heads] : {std::tuple{8, 8, 32, 2}, std::tuple{1, 16, 32, 4}, std::tuple{4, 4, 32, 1},
                                        std::tuple{3, 5, 12, 2}}) {
    GraphAttention layer(GraphAttentionOptions(out, out, heads, rows + cols - 1));
    const auto dist = manhattan_matrix(rows, cols);
    for (double scale : {1.0, 30.0})  // 30: scores far from 0, where an unshifted exp would overflow
      expect_fused_equals_reference(layer, [&](const torch::Tensor& x) { return layer->forward(x, dist); }, rows * cols,
                                    out, scale,
                                    std::to_string(rows) + "x" + std::to_string(cols) + " heads " + std::to_string(heads));
  }
}

// Each cell's neighbourhood is the Manhattan ball: 2r^2 + 2r + 1 cells away from the border, its
// own index first among the cells at distance 0, and the masked tail repeats the cell.
TEST(Models, LocalGraphHoldsTheManhattanBallOfEveryCell) {
  const int rows = 7, cols = 9, r = 2;
  const auto g = local_graph(manhattan_matrix(rows, cols), r);
  ASSERT_EQ(g.width(), 2 * r * r + 2 * r + 1);
  for (int i = 0; i < rows * cols; ++i) {
    const int ri = i / cols, ci = i % cols;
    int expected = 0;
    for (int j = 0; j < rows * cols; ++j) expected += std::abs(j / cols - ri) + std::abs(j % cols - ci) <= r;
    ASSERT_EQ(g.count[i].item<int64_t>(), expected) << "cell " << i;
    for (int k = 0; k < g.width(); ++k) {
      const int64_t j = g.neighbors[i][k].item<int64_t>();
      if (k < expected) {
        EXPECT_EQ(g.distance[i][k].item<int64_t>(), std::abs(j / cols - ri) + std::abs(j % cols - ci));
        EXPECT_LE(g.distance[i][k].item<int64_t>(), r);
      } else {
        EXPECT_EQ(j, i);
      }
    }
  }
}

// The local kernel and its backward against the ATen gather-and-softmax, values and the gradients
// of the input and of every parameter (the distance bias included); and the local form with a
// radius that covers the grid against the dense layer.
TEST(Models, FusedLocalAttentionEqualsTheReferenceOperations) {
  torch::manual_seed(4);
  for (auto [rows, cols, out, heads, radius] : {std::tuple{8, 8, 32, 2, 2}, std::tuple{6, 5, 32, 4, 3},
                                                std::tuple{4, 4, 32, 1, 1}, std::tuple{3, 5, 12, 2, 2}}) {
    GraphAttention layer(GraphAttentionOptions(out, out, heads, rows + cols - 1));
    const auto dist = manhattan_matrix(rows, cols);
    const auto graph = local_graph(dist, radius);
    for (double scale : {1.0, 30.0})
      expect_fused_equals_reference(layer, [&](const torch::Tensor& x) { return layer->forward(x, graph); }, rows * cols,
                                    out, scale,
                                    std::to_string(rows) + "x" + std::to_string(cols) + " heads " + std::to_string(heads) +
                                        " radius " + std::to_string(radius));
    // A radius that reaches every cell is the dense layer.
    const auto x = torch::randn({3, rows * cols, out});
    const auto dense = layer->forward(x, dist);
    const auto full = layer->forward(x, local_graph(dist, rows + cols));
    EXPECT_TRUE(torch::allclose(dense, full, 1e-5, 1e-5)) << rows << "x" << cols;
    // A smaller radius changes the function (the far cells no longer contribute).
    EXPECT_FALSE(torch::allclose(dense, layer->forward(x, graph), 1e-4, 1e-4)) << rows << "x" << cols;
  }
}

// A local GAT scorer stays equivariant under a permutation of the cells with its distances, and
// its spec round-trips through JSON with the radius (a dense spec's JSON has no radius key).
TEST(Models, LocalGatIsPermutationEquivariantAndItsSpecRoundTrips) {
  torch::manual_seed(5);
  ModelSpec spec = small_spec("return", "gat", 5, 5, 4);
  EXPECT_EQ(spec.to_json().find("radius"), std::string::npos);
  spec.gat.radius = 2;
  EXPECT_EQ(ModelSpec::from_json(spec.to_json()), spec);
  EXPECT_DOUBLE_EQ(spec.attended_cells(), 13.0);
  PlanModel m = make_model(spec);
  auto* gat = dynamic_cast<GatScorerImpl*>(m.module.get());
  ASSERT_NE(gat, nullptr);
  ASSERT_TRUE(gat->is_local());
  auto features = gat->node_features(torch::rand({2, 2, 5, 5}), torch::randn({2, 4, 5, 5}), torch::zeros({2}));
  auto perm = torch::randperm(25, torch::kInt64);
  auto dist = gat->distance.index_select(0, perm).index_select(1, perm);
  auto a = gat->forward_nodes(features, gat->distance);
  auto b = gat->forward_nodes(features.index_select(1, perm), dist);
  EXPECT_TRUE(torch::allclose(a, b, 1e-5, 1e-5)) << a << b;
  spec.gat.radius = 8;  // the largest distance of 5x5: dense
  PlanModel dense = make_model(spec);
  EXPECT_FALSE(dynamic_cast<GatScorerImpl*>(dense.module.get())->is_local());
}

TEST(Models, FusedGroupNormMishEqualsTheReferenceOperations) {
  torch::manual_seed(4);
  // 1x16 and 8x8 reach the fixed-size loops (16, 8 and 64 values per channel), 6x6 the generic one
  for (auto [rows, cols] : {std::pair{1, 16}, std::pair{8, 8}, std::pair{6, 6}}) {
    PlanModel m = make_model(small_spec("trajectory", "unet", rows, cols, 5));
    auto state = torch::rand({4, 2, rows, cols});
    auto x = 3 * torch::randn({4, 5, rows, cols});
    auto t = torch::tensor({0.0f, 2.0f, 9.0f, 30.0f});
    torch::Tensor fused, reference;
    {
      torch::NoGradGuard no_grad;
      fused = m.forward(state, x, t);
    }
    reference = m.forward(state, x, t).detach();  // with gradients on: the training kernels
    EXPECT_TRUE(torch::allclose(fused, reference, 1e-4, 1e-4))
        << rows << "x" << cols << ": max difference " << (fused - reference).abs().max().item<float>();
  }
  torch::nn::GroupNorm norm(torch::nn::GroupNormOptions(4, 8));
  auto h = 5 * torch::randn({3, 8, 2, 5});
  auto scale = torch::randn({3, 8}), shift = torch::randn({3, 8}), res = torch::randn({3, 8, 2, 5});
  auto expected = (torch::mish(torch::group_norm(h, 4, norm->weight, norm->bias, 1e-5)) * scale.view({3, 8, 1, 1}) +
                   shift.view({3, 8, 1, 1}) + res).detach();
  torch::NoGradGuard no_grad;
  EXPECT_TRUE(torch::allclose(group_norm_mish(h, *norm, scale, shift, res), expected, 1e-5, 1e-5));
}

TEST(Models, FusedGroupNormMishTrainsLikeTheReferenceOperations) {
  // Values and every gradient (input, gamma, beta, FiLM scale and shift, residual) of the training
  // kernels against autograd through ATen's group norm and Mish: 16, 8, 64 and 10 values per
  // channel, with and without FiLM and residual, and a FiLM row shared by the batch.
  torch::manual_seed(5);
  struct Case {
    std::vector<int64_t> shape;
    int64_t groups;
    bool film, residual, shared;
  };
  const std::vector<Case> cases = {{{4, 8, 1, 16}, 4, true, false, false},
                                   {{3, 16, 8, 8}, 8, false, true, false},
                                   {{2, 4, 2, 4}, 2, true, true, false},
                                   {{3, 6, 2, 5}, 3, true, true, true}};
  for (const Case& k : cases) {
    const int64_t B = k.shape[0], C = k.shape[1];
    torch::nn::GroupNorm norm(torch::nn::GroupNormOptions(k.groups, C));
    {
      torch::NoGradGuard no_grad;
      norm->weight.copy_(1 + 0.5 * torch::randn({C}));
      norm->bias.copy_(0.5 * torch::randn({C}));
    }
    const auto x0 = 4 * torch::randn(k.shape) + 1;
    const auto scale0 = torch::randn({k.shared ? 1 : B, C}), shift0 = torch::randn({k.shared ? 1 : B, C});
    const auto res0 = torch::randn(k.shape), dy = torch::randn(k.shape);
    auto run = [&](bool fused) {
      auto x = x0.clone().requires_grad_(true);
      auto scale = scale0.clone().requires_grad_(true), shift = shift0.clone().requires_grad_(true);
      auto res = res0.clone().requires_grad_(true);
      norm->weight.mutable_grad() = torch::Tensor();
      norm->bias.mutable_grad() = torch::Tensor();
      const auto sc = k.film ? scale.expand({B, C}) : torch::Tensor(), sh = k.film ? shift.expand({B, C}) : torch::Tensor();
      torch::Tensor y;
      if (fused) {
        y = group_norm_mish(x, *norm, sc, sh, k.residual ? res : torch::Tensor());
      } else {
        y = torch::mish(torch::group_norm(x, k.groups, norm->weight, norm->bias, 1e-5));
        if (k.film) y = y * sc.unsqueeze(2).unsqueeze(3) + sh.unsqueeze(2).unsqueeze(3);
        if (k.residual) y = y + res;
      }
      (y * dy).sum().backward();
      std::vector<torch::Tensor> out = {y.detach(), x.grad(), norm->weight.grad().clone(), norm->bias.grad().clone()};
      if (k.film) out.insert(out.end(), {scale.grad(), shift.grad()});
      if (k.residual) out.push_back(res.grad());
      return out;
    };
    const auto fused = run(true), reference = run(false);
    ASSERT_EQ(fused.size(), reference.size());
    const char* names[] = {"y", "dx", "dgamma", "dbeta", "dscale or dres", "dshift", "dres"};
    for (size_t i = 0; i < fused.size(); ++i) {
      ASSERT_TRUE(fused[i].defined()) << names[i];
      EXPECT_EQ(fused[i].sizes(), reference[i].sizes()) << names[i];
      EXPECT_TRUE(torch::allclose(fused[i], reference[i], 1e-4, 1e-4))
          << names[i] << " of " << k.shape << ": max difference " << (fused[i] - reference[i]).abs().max().item<float>();
    }
  }
}

TEST(Models, BroadcastBeliefAndStepGiveThePerSampleOutputs) {
  torch::manual_seed(7);
  // The planner passes one belief and one step broadcast along the batch (stride 0); the U-Nets
  // then compute the FiLM condition once. Same outputs as with every row stored.
  for (auto [rows, cols] : {std::pair{1, 16}, std::pair{8, 8}}) {
    for (const char* family : {"trajectory", "return"}) {
      PlanModel m = make_model(small_spec(family, "unet", rows, cols, 5));
      auto one = torch::rand({1, 2, rows, cols});
      auto x = torch::randn({6, 5, rows, cols});
      auto shared = one.expand({6, 2, rows, cols});
      auto t = torch::full({1}, 7.0f).expand({6});
      ASSERT_EQ(shared.stride(0), 0);
      for (bool grad : {false, true}) {
        torch::AutoGradMode mode(grad);
        auto a = m.forward(shared, x, t).detach(), b = m.forward(shared.contiguous(), x, t.contiguous()).detach();
        EXPECT_TRUE(torch::allclose(a, b, 1e-5, 1e-5))
            << family << " " << rows << "x" << cols << (grad ? " with" : " without") << " gradients: max difference "
            << (a - b).abs().max().item<float>();
      }
    }
  }
}

TEST(Models, SubPixelUpsampleEqualsTheTransposedConvolution) {
  torch::manual_seed(6);
  // one-row grids upsample the columns only (kernel (1, 4)), square grids both axes; odd sizes too
  for (bool row : {true, false}) {
    auto opt = row ? torch::nn::ConvTranspose2dOptions(6, 5, {1, 4}).stride({1, 2}).padding({0, 1})
                   : torch::nn::ConvTranspose2dOptions(6, 5, 4).stride(2).padding(1);
    torch::nn::ConvTranspose2d up(opt);
    auto x = torch::randn({3, 6, row ? 1 : 3, 5});
    auto expected = up->forward(x).detach();  // LibTorch's transposed convolution (gradients on)
    torch::NoGradGuard no_grad;
    auto got = upsample_2x(*up, x);
    ASSERT_EQ(got.sizes(), expected.sizes());
    EXPECT_TRUE(torch::allclose(got, expected, 1e-5, 1e-5))
        << (row ? "1-row" : "2-d") << ": max difference " << (got - expected).abs().max().item<float>();
  }
  torch::nn::ConvTranspose2d other(torch::nn::ConvTranspose2dOptions(2, 2, 3).stride(2).padding(1));
  EXPECT_THROW(upsample_2x(*other, torch::randn({1, 2, 4, 4})), std::invalid_argument);
}

TEST(Models, SubPixelUpsampleTrainsLikeTheTransposedConvolution) {
  // In training the sub-pixel form is differentiated: the input's, weights' and bias's gradients
  // equal the transposed convolution's.
  torch::manual_seed(8);
  for (bool row : {true, false}) {
    auto opt = row ? torch::nn::ConvTranspose2dOptions(6, 5, {1, 4}).stride({1, 2}).padding({0, 1})
                   : torch::nn::ConvTranspose2dOptions(6, 5, 4).stride(2).padding(1);
    torch::nn::ConvTranspose2d up(opt);
    const auto x0 = torch::randn({3, 6, row ? 1 : 4, 4});
    const auto dy = torch::randn_like(up->forward(x0)).detach();
    auto run = [&](bool sub_pixel) {
      auto x = x0.clone().requires_grad_(true);
      up->weight.mutable_grad() = torch::Tensor();
      up->bias.mutable_grad() = torch::Tensor();
      auto y = sub_pixel ? upsample_2x(*up, x) : up->forward(x);
      (y * dy).sum().backward();
      return std::vector<torch::Tensor>{y.detach(), x.grad(), up->weight.grad().clone(), up->bias.grad().clone()};
    };
    const auto got = run(true), expected = run(false);
    const char* names[] = {"y", "dx", "dweight", "dbias"};
    for (size_t i = 0; i < got.size(); ++i)
      EXPECT_TRUE(torch::allclose(got[i], expected[i], 1e-4, 1e-4))
          << (row ? "1-row " : "2-d ") << names[i] << ": max difference " << (got[i] - expected[i]).abs().max().item<float>();
  }
}

TEST(Models, DirectConvolutionMatchesLibTorchsForEveryShapeTheNetworksUse) {
  // conv2d_direct against torch::conv2d: 3x3 at 8x8 and 4x4 (the U-Net's), stride 2 (its
  // downsampling), 1x1 (its skips and output), (1, 3) on a one-row grid, and sizes that fill no
  // register block (3, 17 and 40 output channels, a 5x7 input); with and without bias; only the
  // samples [begin, end) are written.
  struct Case { int64_t b, c, o, h, w, kh, kw, sh, sw, ph, pw; bool bias; };
  const Case cases[] = {{5, 10, 16, 8, 8, 3, 3, 1, 1, 1, 1, true},  {4, 32, 32, 4, 4, 3, 3, 1, 1, 1, 1, true},
                        {3, 16, 16, 8, 8, 3, 3, 2, 2, 1, 1, true},  {3, 32, 16, 8, 8, 1, 1, 1, 1, 0, 0, true},
                        {2, 16, 10, 8, 8, 1, 1, 1, 1, 0, 0, false}, {3, 8, 16, 1, 16, 1, 3, 1, 1, 0, 1, true},
                        {2, 6, 3, 5, 7, 3, 3, 1, 1, 1, 1, false},   {2, 7, 17, 5, 7, 3, 3, 2, 1, 1, 1, true},
                        {2, 64, 40, 4, 4, 3, 3, 1, 1, 1, 1, true},  {1, 4, 5, 6, 6, 3, 3, 1, 1, 0, 0, true}};
  torch::manual_seed(21);
  for (const auto& k : cases) {
    const auto x = torch::randn({k.b, k.c, k.h, k.w});
    const auto w = torch::randn({k.o, k.c, k.kh, k.kw});
    const auto bias = k.bias ? torch::randn({k.o}) : torch::Tensor();
    const auto expected = torch::conv2d(x, w, bias, {k.sh, k.sw}, {k.ph, k.pw});
    cdas::Conv2dShape s;
    s.in_channels = k.c;
    s.out_channels = k.o;
    s.height = k.h;
    s.width = k.w;
    s.kernel_h = k.kh;
    s.kernel_w = k.kw;
    s.stride_h = k.sh;
    s.stride_w = k.sw;
    s.pad_h = k.ph;
    s.pad_w = k.pw;
    ASSERT_EQ(s.out_height(), expected.size(2));
    ASSERT_EQ(s.out_width(), expected.size(3));
    auto y = torch::full_like(expected, 7.0f);
    std::vector<float> scratch(cdas::conv2d_direct_scratch(s));
    const int64_t begin = k.b > 1 ? 1 : 0;
    cdas::conv2d_direct(s, x.data_ptr<float>(), w.data_ptr<float>(), k.bias ? bias.data_ptr<float>() : nullptr,
                        y.data_ptr<float>(), begin, k.b, scratch.data());
    const auto shape = std::to_string(k.c) + "->" + std::to_string(k.o) + " at " + std::to_string(k.h) + "x" +
                       std::to_string(k.w) + ", kernel " + std::to_string(k.kh) + "x" + std::to_string(k.kw) +
                       ", stride " + std::to_string(k.sh) + "x" + std::to_string(k.sw);
    const auto got = y.narrow(0, begin, k.b - begin), want = expected.narrow(0, begin, k.b - begin);
    EXPECT_TRUE(torch::allclose(got, want, 1e-4, 1e-4)) << shape << ": max difference " << (got - want).abs().max().item<float>();
    if (begin > 0) {
      EXPECT_TRUE(y.narrow(0, 0, begin).eq(7.0f).all().item<bool>()) << shape << ": wrote outside [begin, end)";
    }
  }
}

TEST(Models, ConvolutionWithoutGradientsMatchesTheModuleAndKeepsGradientsWithThem) {
  // cdas::conv2d_forward: the module's values without gradients, and its values and gradients in
  // training, on whichever path this host takes (ctest runs the suite with each path forced).
  torch::manual_seed(22);
  torch::nn::Conv2d conv(torch::nn::Conv2dOptions(12, 24, 3).stride(2).padding(1));
  const auto x = torch::randn({6, 12, 8, 8});
  {
    torch::NoGradGuard no_grad;
    const auto got = cdas::conv2d_forward(*conv, x), want = conv->forward(x);
    EXPECT_TRUE(torch::allclose(got, want, 1e-4, 1e-4)) << (got - want).abs().max().item<float>();
  }
  const auto dy = torch::randn({6, 24, 4, 4});
  auto xg = x.clone().requires_grad_(true);
  const auto yg = cdas::conv2d_forward(*conv, xg);
  (yg * dy).sum().backward();
  const auto wgrad = conv->weight.grad().clone(), bgrad = conv->bias.grad().clone();
  conv->weight.mutable_grad() = torch::Tensor();
  conv->bias.mutable_grad() = torch::Tensor();
  auto xr = x.clone().requires_grad_(true);
  const auto yr = conv->forward(xr);
  (yr * dy).sum().backward();
  EXPECT_TRUE(torch::allclose(yg, yr, 1e-4, 1e-4));
  EXPECT_TRUE(torch::allclose(xg.grad(), xr.grad(), 1e-4, 1e-4));
  EXPECT_TRUE(torch::allclose(wgrad, conv->weight.grad(), 1e-4, 1e-4));
  EXPECT_TRUE(torch::allclose(bgrad, conv->bias.grad(), 1e-4, 1e-4));
}

TEST(Models, MishMatchesTorchMishAndItsGradient) {
  auto x = torch::cat({torch::linspace(-30, 30, 601), torch::tensor({-1e4f, -88.0f, 88.0f, 1e4f})}).requires_grad_(true);
  auto ours = cdas::mish(x);
  auto ref = torch::mish(x);
  EXPECT_TRUE(torch::allclose(ours, ref, 1e-6, 1e-6)) << (ours - ref).abs().max().item<float>();
  auto g_ours = torch::autograd::grad({ours.sum()}, {x})[0];
  auto g_ref = torch::autograd::grad({ref.sum()}, {x})[0];
  EXPECT_TRUE(torch::allclose(g_ours, g_ref, 1e-5, 1e-6)) << (g_ours - g_ref).abs().max().item<float>();
  torch::NoGradGuard no_grad;  // the no-grad path gives the same values
  EXPECT_TRUE(torch::equal(cdas::mish(x), ours.detach()));
}

TEST(Schedule, CosineClosedForm) {
  const int T = 64;
  const NoiseSchedule s(T, ScheduleKind::kCosine);
  auto f = [&](double i) { return std::pow(std::cos(((i / T) + 0.008) / 1.008 * M_PI / 2), 2); };
  EXPECT_NEAR(s.alphas_cumprod[0], f(1) / f(0), 1e-12);
  EXPECT_NEAR(s.betas[0], 1 - f(1) / f(0), 1e-12);
  for (int t = 0; t < T - 1; ++t) EXPECT_NEAR(s.alphas_cumprod[size_t(t)], f(t + 1) / f(0), 1e-10) << t;
  EXPECT_DOUBLE_EQ(s.betas[T - 1], 0.999);  // clipped: f(T) = 0
  EXPECT_NEAR(s.alphas_cumprod[T - 1], s.alphas_cumprod[T - 2] * 0.001, 1e-15);
  EXPECT_DOUBLE_EQ(s.posterior_variance[0], 0.0);
  for (int t = 1; t < T; ++t) {
    const double b = s.betas[size_t(t)], ab = s.alphas_cumprod[size_t(t)], abp = s.alphas_cumprod[size_t(t - 1)];
    EXPECT_NEAR(s.posterior_variance[size_t(t)], b * (1 - abp) / (1 - ab), 1e-14);
    EXPECT_NEAR(s.coef1[size_t(t)], b * std::sqrt(abp) / (1 - ab), 1e-12);
  }
}

TEST(Schedule, LinearEnds) {
  const NoiseSchedule s(1000, ScheduleKind::kLinear);
  EXPECT_NEAR(s.betas.front(), 1e-4, 1e-12);
  EXPECT_NEAR(s.betas.back(), 2e-2, 1e-12);
  EXPECT_NEAR(s.alphas_cumprod.back(), std::exp(std::accumulate(s.betas.begin(), s.betas.end(), 0.0,
                                                                [](double a, double b) { return a + std::log1p(-b); })),
              1e-12);
}

TEST(Schedule, RespacingKeepsAlphaBarAtKeptSteps) {
  const NoiseSchedule s(64, ScheduleKind::kCosine);
  for (int k : {1, 8, 16, 32, 64}) {
    const NoiseSchedule r = s.respaced(k);
    EXPECT_EQ(r.size(), k);
    EXPECT_EQ(r.timesteps.back(), 63);
    if (k > 1) {
      EXPECT_EQ(r.timesteps.front(), 0);
    }
    for (int i = 0; i < r.size(); ++i)
      EXPECT_NEAR(r.alphas_cumprod[size_t(i)], s.alphas_cumprod[size_t(r.timesteps[size_t(i)])], 1e-12);
  }
  const NoiseSchedule same = s.respaced(64);
  for (int i = 0; i < 64; ++i) EXPECT_NEAR(same.betas[size_t(i)], s.betas[size_t(i)], 1e-12);
  EXPECT_THROW(s.respaced(65), std::invalid_argument);
}

TEST(Models, BeliefPositionModelsReadTheAgentsCellAndBeliefModelsSkipIt) {
  torch::manual_seed(11);
  torch::NoGradGuard no_grad;
  const int rows = 8, cols = 8, H = 5;
  auto belief = torch::rand({4, 2, rows, cols});
  const auto at_a = append_position(belief, torch::tensor({0, 9, 27, 63}));
  const auto at_b = append_position(belief, torch::tensor({63, 27, 9, 0}));
  ASSERT_EQ(at_a.size(1), 3);
  EXPECT_TRUE(torch::equal(at_a.narrow(1, 0, 2), belief));
  EXPECT_EQ(at_a.select(1, 2).sum().item<float>(), 4.0f);  // one cell per sample
  EXPECT_EQ(at_a[1][2][1][1].item<float>(), 1.0f);          // cell 9 = row 1, col 1
  auto x = torch::randn({4, H, rows, cols}), t = torch::full({4}, 3.0f);

  ModelSpec with = small_spec("trajectory", "unet", rows, cols, H);
  with.state = "belief_position";
  PlanModel m = make_model(with);
  const auto a = m.forward(at_a, x, t), b = m.forward(at_b, x, t);
  EXPECT_GT((a - b).abs().max().item<float>(), 1e-4) << "the output ignores the agent's cell";
  // Broadcast along the batch (the sampler's layout), as with every row stored.
  const auto one = at_a.narrow(0, 0, 1).expand({4, 3, rows, cols});
  EXPECT_TRUE(torch::allclose(m.forward(one, x, t), m.forward(one.contiguous(), x, t), 1e-5, 1e-5));
  try {
    m.forward(belief, x, t);
    ADD_FAILURE() << "a belief_position model took a 2-channel state";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("belief_position"), std::string::npos) << e.what();
  }

  // A belief model handed the planner's 3-channel state reads the belief alone.
  for (const char* family : {"trajectory", "return"}) {
    PlanModel plain = make_model(small_spec(family, "unet", rows, cols, H));
    EXPECT_TRUE(torch::equal(plain.forward(at_a, x, t), plain.forward(belief, x, t))) << family;
    EXPECT_TRUE(torch::equal(plain.forward(at_a, x, t), plain.forward(at_b, x, t))) << family;
  }
  PlanModel gat = make_model(small_spec("return", "gat", rows, cols, H));
  EXPECT_TRUE(torch::equal(gat.forward(at_a, x, t), gat.forward(belief, x, t)));
}

TEST(Models, GainModelsReadThePerActionGainMapsComputedFromTheBelief) {
  torch::manual_seed(12);
  torch::NoGradGuard no_grad;
  const int rows = 8, cols = 8, H = 5;
  const double sigma = 0.35;
  // A belief as the simulator leaves it: var = sigma^2 / (1 + looks), mean of those looks.
  auto looks = torch::randint(0, 6, {2, 1, rows, cols}, torch::kFloat32);
  auto var = sigma * sigma / (1 + looks);
  auto mean = (1.0 / 64 + looks * 0.3 * torch::rand({2, 1, rows, cols})) / (1 + looks);
  auto belief = torch::cat({mean, var}, 1).to(torch::kFloat32);
  const auto with_position = append_position(belief, torch::tensor({3, 40}));
  const auto state = append_gain_maps(with_position, sigma, 3);
  ASSERT_EQ(state.size(1), 7);
  EXPECT_TRUE(torch::equal(state.narrow(1, 0, 3), with_position));
  const auto maps = GainMaps::shared(sigma, Grid{rows, cols}, 3);
  std::vector<float> expected(4 * 64);
  const auto b1 = belief[1].contiguous();
  maps->compute(b1.data_ptr<float>(), b1.data_ptr<float>() + 64, expected.data());
  EXPECT_TRUE(torch::equal(state[1].narrow(0, 3, 4).flatten(), torch::from_blob(expected.data(), {256})));
  EXPECT_EQ(state.narrow(1, 3, 4).max().item<float>(), 1.0f);

  ModelSpec with = small_spec("trajectory", "unet", rows, cols, H);
  with.state = "belief_position_gain";
  with.sigma = sigma;
  EXPECT_EQ(with.state_channels(), 7);
  EXPECT_TRUE(torch::equal(model_state(with, belief, torch::tensor({3, 40})), state));
  PlanModel m = make_model(with);
  auto x = torch::randn({2, H, rows, cols}), t = torch::full({2}, 3.0f);
  auto flat = state.clone();
  flat.narrow(1, 3, 4).fill_(0.5f);
  EXPECT_GT((m.forward(state, x, t) - m.forward(flat, x, t)).abs().max().item<float>(), 1e-4)
      << "the output ignores the gain maps";
  try {
    m.forward(with_position, x, t);
    ADD_FAILURE() << "a belief_position_gain model took a 3-channel state";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("belief_position_gain"), std::string::npos) << e.what();
  }
  // A belief_position model handed the 7-channel state reads its first three channels.
  ModelSpec position = small_spec("trajectory", "unet", rows, cols, H);
  position.state = "belief_position";
  PlanModel p = make_model(position);
  EXPECT_TRUE(torch::equal(p.forward(state, x, t), p.forward(with_position, x, t)));
  EXPECT_EQ(ModelSpec::from_json(with.to_json()), with);

  // The GAT return model reads the maps as node features; a U-Net return model does not take them.
  ModelSpec ret = small_spec("return", "gat", rows, cols, H);
  ret.state = "belief_position_gain";
  ret.sigma = sigma;
  PlanModel nu = make_model(ret);
  EXPECT_EQ(nu.forward(state, x, t).sizes(), torch::IntArrayRef({2}));
  EXPECT_GT((nu.forward(state, x, t) - nu.forward(flat, x, t)).abs().max().item<float>(), 1e-5)
      << "the return model ignores the gain maps";
  ModelSpec unet_ret = small_spec("return", "unet", rows, cols, H);
  unet_ret.state = "belief_position_gain";
  EXPECT_THROW(unet_ret.check(), std::invalid_argument);
}

TEST(Models, TheStateKeyRoundTripsAndOlderSpecsReadAsBelief) {
  ModelSpec plain = small_spec("trajectory", "unet", 8, 8, 5);
  EXPECT_EQ(plain.to_json().find("\"state\""), std::string::npos);  // older readers see the same spec
  EXPECT_EQ(ModelSpec::from_json(plain.to_json()).state, "belief");
  ModelSpec with = plain;
  with.state = "belief_position";
  EXPECT_EQ(with.state_channels(), 3);
  EXPECT_EQ(ModelSpec::from_json(with.to_json()), with);
  EXPECT_GT(with.min_parameters(), plain.min_parameters());
  ModelSpec ret = small_spec("return", "gat", 8, 8, 5);
  ret.state = "belief_position";
  try {
    ret.check();
    ADD_FAILURE() << "a return model took state belief_position";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("spec key 'state'"), std::string::npos) << e.what();
  }
  ret.state = "position";
  try {
    ret.check();
    ADD_FAILURE() << "state 'position' was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expected one of belief, belief_position, belief_position_gain"), std::string::npos) << e.what();
  }
}
