// Training: every family learns on a tiny run, checkpoints save, load and resume exactly, and
// runs that would overwrite or mismatch are refused by name.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>

#include "cli.h"
#include "config/config.h"
#include "core/files.h"
#include "models/checkpoint.h"
#include "tiny_models.h"
#include "tiny_run.h"
#include "trainers/batch_order.h"
#include "trainers/family.h"
#include "trainers/trainer.h"

using namespace cdas;
using test_util::TinyRun;
using test_util::val_losses;
namespace fs = std::filesystem;

TEST(Training, TinyRunLowersValidationLossForEveryFamily) {
  for (const char* family : {"trajectory", "return", "distance"}) {
    TinyRun run(std::string("lower_") + family, family);
    TrainOptions o;
    o.progress = false;
    const TrainSummary s = train_model(run.config, o);
    EXPECT_EQ(s.steps, 60);
    const auto losses = val_losses(run.config.train.out + "/metrics.jsonl");
    ASSERT_GE(losses.size(), 3u);
    EXPECT_LT(losses.back(), losses.front()) << family;
    EXPECT_TRUE(fs::exists(run.config.train.out + "/config.yaml"));
  }
}

TEST(Training, SaveLoadGivesIdenticalOutputs) {
  TinyRun run("saveload", "trajectory");
  TrainOptions o;
  o.progress = false;
  run.config.train.steps = 10;
  train_model(run.config, o);
  PlanModel a = load_model(run.config.train.out, "trajectory");
  PlanModel b = load_model(run.config.train.out + "/checkpoint.pt", "");
  torch::manual_seed(3);
  auto state = torch::rand({2, 2, 1, 16}), x = torch::randn({2, 4, 1, 16}), t = torch::tensor({1.0f, 9.0f});
  EXPECT_TRUE(torch::equal(a.forward(state, x, t), b.forward(state, x, t)));
}

TEST(Training, ResumeEqualsUninterruptedTraining) {
  TinyRun run("resume", "trajectory");
  test_util::expect_resume_equals_uninterrupted(run, "trajectory", 24, 12);
}

TEST(Training, AnExistingRunNeedsResumeOrOverwrite) {
  TinyRun run("existing", "distance");
  run.config.train.steps = 2;
  TrainOptions o;
  o.progress = false;
  train_model(run.config, o);
  const std::string ckpt = run.config.train.out + "/checkpoint.pt";
  const auto before = fs::last_write_time(ckpt);
  try {
    train_model(run.config, o);
    FAIL() << "trained over an existing checkpoint";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("train.out"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--overwrite"), std::string::npos) << e.what();
  }
  EXPECT_EQ(fs::last_write_time(ckpt), before);
  // --resume with another learning rate or batch is another run.
  TrainOptions resume = o;
  resume.resume = true;
  Config changed = run.config;
  changed.train.steps = 4;
  changed.train.lr *= 2;
  changed.train.batch += 1;
  try {
    train_model(changed, resume);
    FAIL() << "resumed with a changed config";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("train.lr"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("train.batch"), std::string::npos) << e.what();
  }
  // The same data file under another spelling of its path resumes.
  Config same = run.config;
  same.train.data = "./" + fs::relative(same.train.data).string();
  same.train.steps = 2;
  EXPECT_EQ(train_model(same, resume).start_step, 2);
  TrainOptions again = o;
  again.overwrite = true;
  EXPECT_EQ(train_model(run.config, again).start_step, 0);
}

#if defined(CDAS_BIN) && defined(CDAS_SOURCE_DIR)
// A disk that fills up while the checkpoint is written: exit 1 naming it and the reason, the
// earlier checkpoint byte for byte as it was, no temporary file left (tests/support/full_disk.sh).
TEST(Training, AFullDiskLeavesThePreviousCheckpointAndNoTemporary) {
  TinyRun run("full_disk", "trajectory");
  run.config.train.steps = 4;
  run.config.train.checkpoint_every = 2;
  const fs::path cfg = run.dir / "train.yaml";
  write_file_atomic(cfg.string(), run.config.to_yaml());
  TrainOptions o;
  o.progress = false;
  train_model(run.config, o);
  const fs::path ckpt = fs::path(run.config.train.out) / "checkpoint.pt";
  const std::string before = read_file(ckpt.string());
  const fs::path log = run.dir.string() + ".log";
  const int rc = test_util::run_cli_on_full_disk(8, run.dir, "train -q --overwrite --config " + cfg.string(), log);
  const std::string said = read_file(log.string());
  fs::remove(log);
  EXPECT_EQ(rc, 1) << said;
  EXPECT_NE(said.find("cannot write '" + ckpt.string() + "'"), std::string::npos) << said;
  EXPECT_EQ(said.find("terminate"), std::string::npos) << said;
  EXPECT_EQ(read_file(ckpt.string()), before);
  for (const auto& e : fs::directory_iterator(ckpt.parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}
#endif

TEST(Training, MismatchedCheckpointsGiveNamedErrors) {
  TinyRun run("mismatch", "return");
  run.config.train.steps = 2;
  TrainOptions o;
  o.progress = false;
  train_model(run.config, o);
  const std::string ckpt = run.config.train.out + "/checkpoint.pt";
  try {
    load_model(ckpt, "trajectory");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("holds a 'return' model"), std::string::npos) << e.what();
  }
  // The checkpoint records the commit and build that wrote it.
  const std::string provenance = read_checkpoint_meta(ckpt).provenance_json;
  EXPECT_NE(provenance.find("\"commit\""), std::string::npos) << provenance;
  EXPECT_NE(provenance.find("\"libtorch\""), std::string::npos) << provenance;
  ModelSpec wider = read_checkpoint_meta(ckpt).spec;
  wider.gat.dim = 16;
  PlanModel m = make_model(wider);
  try {
    load_checkpoint(ckpt, "return", m, nullptr, nullptr);
    FAIL();
  } catch (const std::runtime_error& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("parameter 'input.weight'"), std::string::npos) << w;
    EXPECT_NE(w.find("has shape [8, 7]"), std::string::npos) << w;
    EXPECT_NE(w.find("expects [16, 7]"), std::string::npos) << w;
  }
  EXPECT_THROW(load_model(run.dir.string() + "/nope.pt", ""), std::runtime_error);
}

TEST(Training, LearningRateWarmsUpThenDecays) {
  TrainConfig t;
  t.lr = 1e-3;
  t.warmup = 10;
  t.steps = 110;
  t.lr_min_ratio = 0.1;
  EXPECT_NEAR(learning_rate(t, 0), 1e-4, 1e-12);
  EXPECT_NEAR(learning_rate(t, 9), 1e-3, 1e-12);
  EXPECT_NEAR(learning_rate(t, 10), 1e-3, 1e-12);
  EXPECT_NEAR(learning_rate(t, 60), 0.55e-3, 1e-12);
  EXPECT_NEAR(learning_rate(t, 110), 1e-4, 1e-12);
}

namespace {

float max_weight_difference(const PlanModel& a, const PlanModel& b) {
  float worst = 0;
  auto pa = a.module->parameters(true), pb = b.module->parameters(true);
  EXPECT_EQ(pa.size(), pb.size());
  for (size_t i = 0; i < pa.size() && i < pb.size(); ++i) worst = std::max(worst, (pa[i] - pb[i]).abs().max().item<float>());
  auto ba = a.module->buffers(true), bb = b.module->buffers(true);
  for (size_t i = 0; i < ba.size() && i < bb.size(); ++i)
    if (ba[i].is_floating_point()) worst = std::max(worst, (ba[i] - bb[i]).abs().max().item<float>());
  return worst;
}

}  // namespace

TEST(Training, InitStartsFromACheckpointsWeightsAndRefusesAnotherArchitecture) {
  TinyRun run("init", "return");
  run.config.train.steps = 10;
  TrainOptions o;
  o.progress = false;
  train_model(run.config, o);
  const std::string first = run.config.train.out;
  const PlanModel start = load_model(first, "return");

  // One step at a vanishing learning rate from train.init: the weights and the output
  // normalisation are the checkpoint's.
  Config tune = run.config;
  tune.train.init = first;
  tune.train.out = (run.dir / "tuned").string();
  tune.train.steps = 1;
  tune.train.warmup = 0;
  tune.train.lr = 1e-12;
  train_model(tune, o);
  EXPECT_LT(max_weight_difference(load_model(tune.train.out, "return"), start), 1e-6f);

  // An exported bundle of the checkpoint starts the same weights.
  const std::string bundle = (run.dir / "bundle").string();
  export_bundle(first, bundle);
  Config from_bundle = tune;
  from_bundle.train.init = bundle;
  from_bundle.train.out = (run.dir / "from_bundle").string();
  train_model(from_bundle, o);
  EXPECT_LT(max_weight_difference(load_model(from_bundle.train.out, "return"), start), 1e-6f);

  // The same run without train.init starts from the seed's random weights.
  Config fresh = tune;
  fresh.train.init = "";
  fresh.train.out = (run.dir / "fresh").string();
  train_model(fresh, o);
  EXPECT_GT(max_weight_difference(load_model(fresh.train.out, "return"), start), 1e-3f);

  Config wider = tune;
  wider.model.gat.dim = 16;
  wider.train.out = (run.dir / "wider").string();
  try {
    train_model(wider, o);
    FAIL() << "fine-tuned a checkpoint of another architecture";
  } catch (const ConfigError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("train.init"), std::string::npos) << w;
    EXPECT_NE(w.find("architecture"), std::string::npos) << w;
  }
  Config missing = tune;
  missing.train.init = (run.dir / "no_such_run").string();
  missing.train.out = (run.dir / "missing").string();
  try {
    train_model(missing, o);
    FAIL() << "fine-tuned a checkpoint that does not exist";
  } catch (const ConfigError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("train.init"), std::string::npos) << w;
    EXPECT_NE(w.find("no_such_run"), std::string::npos) << w;
  }
}

TEST(Training, ABeliefPositionTrajectoryModelTrainsSavesItsStateAndOnlyForTrajectories) {
  // Trains a tiny model that reads `state`: its validation loss falls and its spec keeps the state.
  auto trained = [](const std::string& name, const std::string& family, const std::string& state) {
    TinyRun run(name, family);
    run.config.model.state = state;
    run.config.train.steps = 30;
    const auto losses = run.train_for_val_losses();
    EXPECT_GE(losses.size(), 2u) << name;
    if (losses.size() >= 2) {
      EXPECT_LT(losses.back(), losses.front()) << name;
    }
    PlanModel m = load_model(run.config.train.out, family);
    EXPECT_EQ(m.spec.state, state) << name;
    return m;
  };
  PlanModel m = trained("position", "trajectory", "belief_position");
  torch::manual_seed(3);
  auto belief = torch::rand({2, 2, 1, 16}), x = torch::randn({2, 4, 1, 16}), t = torch::tensor({1.0f, 9.0f});
  auto at_0 = append_position(belief, torch::tensor({0, 0})), at_15 = append_position(belief, torch::tensor({15, 15}));
  EXPECT_FALSE(torch::equal(m.forward(at_0, x, t), m.forward(at_15, x, t)));
  trained("gain", "trajectory", "belief_position_gain");
  trained("gain_return", "return", "belief_position_gain");

  TinyRun other("position_return", "return");
  other.config.model.state = "belief_position";
  other.config.train.steps = 2;
  try {
    other.train_for_val_losses();
    FAIL() << "a return model trained with model.state belief_position";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'model.state'"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(other.config.train.out + "/checkpoint.pt"));
}

TEST(Training, AReturnModelLearnsSearchValuesAndOnlyAReturnModelDoes) {
  for (const std::string target : {"rollout", "plan_gain"}) {
    TinyRun run("search_" + target, "return");
    run.config.train.return_target = target;
    run.config.train.target_alternatives = 2;
    run.config.train.target_samples = 16;
    run.config.train.target_horizon = 10;
    run.config.train.target_k = 1;
    run.config.train.target_episodes = 40;
    run.config.train.target_centre = target == "rollout";
    run.config.train.steps = 30;
    const auto losses = run.train_for_val_losses();
    ASSERT_GE(losses.size(), 2u) << target;
    EXPECT_LT(losses.back(), losses.front()) << target;
    std::ifstream in(run.config.train.out + "/config.json");
    const auto saved = nlohmann::json::parse(in);
    EXPECT_EQ(saved["train"]["return_target"], target);
  }
  auto refused = [](const std::string& family, int alternatives, const std::string& key) {
    TinyRun other("search_refused", family);
    other.config.train.return_target = "rollout";
    other.config.train.target_alternatives = alternatives;
    other.config.train.target_centre = true;
    other.config.train.steps = 2;
    try {
      other.train_for_val_losses();
      ADD_FAILURE() << "trained a " << family << " model with " << alternatives << " alternatives";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("key '" + key + "'"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(other.config.train.out + "/checkpoint.pt"));
  };
  refused("trajectory", 2, "train.return_target");
  refused("return", 0, "train.target_centre");
}

TEST(Training, ListwiseReturnLossIsTheDivergenceOfEachWindowsRanking) {
  // Two windows of two variants, T = 2: targets (0, 2 ln 3) put 1/4 and 3/4 on the variants;
  // predictions (5, 5) put 1/2 on each: KL = 1/4 ln(1/2) + 3/4 ln(3/2). The second window's
  // predictions are its targets shifted by a constant: KL 0.
  const double ln3 = std::log(3.0);
  auto pred = torch::tensor({5.0f, 5.0f, 1.5f, -0.5f}, torch::requires_grad());
  const auto target = torch::tensor({0.0f, float(2 * ln3), 4.0f, 2.0f});
  const auto temperature = torch::tensor({2.0f});
  const torch::Tensor loss = listwise_return_loss(pred, target, 2, temperature);
  const double first = 0.25 * std::log(0.5) + 0.75 * std::log(1.5);
  EXPECT_NEAR(loss.item<double>(), first / 2, 1e-6);
  loss.backward();
  // d/dpred = (q - p) / (T * groups): (1/2 - 1/4) / 4 for the first variant, 0 for the second window.
  const auto g = pred.grad();
  EXPECT_NEAR(g[0].item<double>(), 0.0625, 1e-6);
  EXPECT_NEAR(g[1].item<double>(), -0.0625, 1e-6);
  EXPECT_NEAR(g[2].item<double>(), 0.0, 1e-6);
  EXPECT_NEAR(g[3].item<double>(), 0.0, 1e-6);
  EXPECT_THROW(listwise_return_loss(torch::zeros({3}), torch::zeros({3}), 2, temperature), c10::Error);
}

TEST(Training, GroupedBatchOrderKeepsEachWindowsVariantsTogetherAndCoversAnEpoch) {
  BatchOrder order(12, 7, 3);
  std::vector<int> seen(12, 0);
  for (std::int64_t step = 0; step < 2; ++step) {
    const auto b = order.batch(step, 6);
    ASSERT_EQ(b.size(), 6u);
    for (std::size_t i = 0; i < b.size(); i += 3) {
      EXPECT_EQ(b[i] % 3, 0u);
      EXPECT_EQ(b[i + 1], b[i] + 1);
      EXPECT_EQ(b[i + 2], b[i] + 2);
    }
    for (const auto w : b) ++seen[w];
  }
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), 12);  // two batches of 6: one epoch, each window once
  BatchOrder again(12, 7, 3);
  EXPECT_EQ(again.batch(1, 6), order.batch(1, 6));  // a resumed run sees the same batch
  EXPECT_THROW(BatchOrder(10, 7, 3), std::invalid_argument);
}

TEST(Training, AListwiseReturnModelLearnsToRankVariantsAndIsRefusedWithoutThem) {
  TinyRun run("listwise", "return");
  run.config.train.return_target = "rollout";
  run.config.train.return_loss = "listwise";
  run.config.train.target_alternatives = 3;
  run.config.train.target_samples = 16;
  run.config.train.target_horizon = 10;
  run.config.train.target_k = 1;
  run.config.train.target_episodes = 40;
  run.config.train.target_centre = true;
  run.config.train.steps = 40;
  const auto losses = run.train_for_val_losses();
  ASSERT_GE(losses.size(), 2u);
  EXPECT_GE(losses.back(), 0.0);  // a divergence
  EXPECT_LT(losses.back(), losses.front());
  auto refused = [&](const std::string& key, const std::function<void(Config&)>& change) {
    TinyRun other("listwise_refused", "return");
    other.config.train = run.config.train;
    other.config.train.data = other.config.data.out;
    other.config.train.out = (other.dir / "run").string();
    other.config.train.steps = 2;
    change(other.config);
    try {
      other.train_for_val_losses();
      ADD_FAILURE() << "trained with a listwise loss it cannot take; expected an error naming " << key;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("key '" + key + "'"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(other.config.train.out + "/checkpoint.pt"));
  };
  refused("train.return_loss", [](Config& c) { c.train.return_target = "realised"; c.train.target_centre = false; });
  refused("train.return_loss", [](Config& c) { c.train.target_alternatives = 0; c.train.target_centre = false; });
  refused("train.return_loss", [](Config& c) { c.train.model = "trajectory"; });
  refused("train.batch", [](Config& c) { c.train.batch = 18; });
}

// A checkpoint written before a training key existed resumes when the config gives that key its
// default, and not when it sets another value; a changed key is named.
TEST(Training, ResumeTreatsAKeyTheCheckpointLacksAsItsDefault) {
  TinyRun run("resume_keys", "return");
  auto old = nlohmann::json::parse(run.config.to_json());
  old["train"].erase("target_alternatives_from");
  old["train"].erase("target_alternative_temperature");
  EXPECT_NO_THROW(check_resume_config("ckpt", old.dump(), run.config));
  Config sampled = run.config;
  sampled.train.target_alternatives_from = "sampled";
  try {
    check_resume_config("ckpt", old.dump(), sampled);
    FAIL() << "resumed a run with another alternatives choice";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("train.target_alternatives_from \"top_eig\" -> \"sampled\""), std::string::npos) << e.what();
  }
  Config faster = run.config;
  faster.train.lr *= 2;
  EXPECT_THROW(check_resume_config("ckpt", old.dump(), faster), ConfigError);
  EXPECT_THROW(check_resume_config("ckpt", "not json", run.config), ConfigError);
}
