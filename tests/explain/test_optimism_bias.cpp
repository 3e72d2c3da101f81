// `cdas explain optimism-bias`: Diffuser's generated belief frames against the beliefs it then met.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "config/config.h"
#include "explain/optimism_bias.h"
#include "models/checkpoint.h"
#include "tiny_run.h"
#include "trainers/trainer.h"

using namespace cdas;
using test_util::TinyRun;

TEST(Diffuser, TinyTrainingAndTheOptimismBiasReplay) {
  TinyRun traj("diffuser", "diffuser"), value("diffuser_value", "diffuser_value");
  TrainOptions o;
  o.progress = false;
  traj.config.train.steps = value.config.train.steps = 20;
  const TrainSummary st = train_model(traj.config, o);
  const TrainSummary sv = train_model(value.config, o);
  EXPECT_GT(st.val_loss, 0);
  EXPECT_GT(sv.val_loss, 0);
  EXPECT_EQ(read_checkpoint_meta(traj.config.train.out + "/checkpoint.pt").spec.frame_channels, 3);

  Config c = parse_config("grid: {rows: 1, cols: 16}\n", "t");
  c.diffuser.trajectory = traj.config.train.out;
  c.diffuser.value = value.config.train.out;
  c.diffuser.samples = 4;
  c.diffuser.steps = 8;
  c.eval.max_measurements = 4;
  c.threads = 1;
  OptimismBiasOptions bo;
  bo.decisions = 2;
  bo.out_dir = (traj.dir / "explain").string();
  const OptimismBiasSummary s = explain_optimism_bias(c, bo, "/nonexistent");  // no plot script: JSON only
  EXPECT_EQ(s.decisions, 2);
  EXPECT_TRUE(s.png.empty());
  const auto j = nlohmann::json::parse(std::ifstream(s.json));
  ASSERT_EQ(j["decisions"].size(), 2u);
  const auto& d0 = j["decisions"][0];
  EXPECT_EQ(d0["generated_means"].size(), 4u);  // H frames, each 16 cells
  EXPECT_EQ(d0["generated_means"][1].size(), 16u);
  EXPECT_EQ(d0["real_means"].size(), 4u);       // s_t and the beliefs after 1..3 executed measurements
  EXPECT_EQ(d0["real_means"][0], d0["generated_means"][0]);
  EXPECT_EQ(j["summary"]["frames"].get<int>(), s.frames);
  bo.trial = 99;
  EXPECT_THROW(explain_optimism_bias(c, bo, "/nonexistent"), ConfigError);
}
