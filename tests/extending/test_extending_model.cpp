// docs/extending.md's model example, built and trained: a few optimiser steps fit a return that is
// the summed mean of the looked-at cells, and its parameters round-trip through torch::save.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

#include "mean_gain_return.h"

using namespace cdas;

TEST(Extending, TheExampleModelLearnsAndRoundTrips) {
  torch::manual_seed(0);
  const int64_t B = 64, H = 4, rows = 4, cols = 4;
  MeanGainReturn model(MeanGainReturnOptions(H).hidden(8));
  const auto state = torch::stack({torch::rand({B, rows, cols}), torch::rand({B, rows, cols}) * 0.1}, 1);
  const auto plan = torch::where(torch::rand({B, H, rows, cols}) < 0.2, torch::ones({1}), -torch::ones({1}));
  const auto target = (((plan + 1) / 2) * state.select(1, 0).unsqueeze(1)).sum({1, 2, 3});
  EXPECT_EQ(model->forward(state, plan).sizes(), torch::IntArrayRef({B}));
  torch::optim::Adam opt(model->parameters(), torch::optim::AdamOptions(1e-2));
  auto loss_of = [&] { return torch::mse_loss(model->forward(state, plan), target); };
  const double before = loss_of().item<double>();
  for (int step = 0; step < 300; ++step) {
    opt.zero_grad();
    auto loss = loss_of();
    loss.backward();
    opt.step();
  }
  const double after = loss_of().item<double>();
  EXPECT_LT(after, 0.1 * before) << before << " -> " << after;

  const auto path = std::filesystem::temp_directory_path() / ("cdas_example_model_" + std::to_string(::getpid()) + ".pt");
  torch::save(model, path.string());
  MeanGainReturn back(MeanGainReturnOptions(H).hidden(8));
  torch::load(back, path.string());
  EXPECT_TRUE(torch::allclose(model->forward(state, plan), back->forward(state, plan)));
  std::filesystem::remove(path);
}
