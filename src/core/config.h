// Typed configuration read from YAML. Every section is a plain struct with defaults and a
// `visit` template that lists its fields once; the reader, the writer and the printer are
// visitors, so a field added to a struct is read, validated, written and printed everywhere.
#pragma once

#include "core/errors.h"

#include <cstdint>
#include <climits>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace cdas {

// A config problem: names the source (file or --set), the key path and what was expected.
// Command-line apps map it to exit status 2.
class ConfigError : public InputError {
 public:
  using InputError::InputError;
};

// Allowed values for a field, with the words used in error messages.
template <typename T>
struct Constraint {
  std::function<bool(const T&)> ok;
  std::string expected;
};

Constraint<int> int_range(int lo, int hi);
Constraint<std::int64_t> int64_range(std::int64_t lo, std::int64_t hi);
Constraint<double> real_range(double lo, double hi, bool lo_open = false);
Constraint<std::string> one_of(std::vector<std::string> choices);
Constraint<bool> any_bool();
Constraint<std::vector<std::string>> nonempty_list();
Constraint<std::string> nonempty_string(const std::string& what);
Constraint<std::vector<int>> positive_int_list(int hi = 64, const std::string& example = "[1, 2]");

struct GridConfig {
  int rows = 1;
  int cols = 16;
  template <class V>
  void visit(V& v) {
    v.field("rows", rows, int_range(1, 1024));
    v.field("cols", cols, int_range(1, 1024));
  }
};

struct SensingConfig {
  double sigma = 0.0625;  // observation noise standard deviation
  int fov_depth = 3;      // wedge depth in cells (2, 4, 6 cells at depths 1, 2, 3)
  template <class V>
  void visit(V& v) {
    v.field("sigma", sigma, real_range(1e-4, 10.0));  // below 1e-4 the belief's 1/sigma^2 terms lose all precision
    v.field("fov_depth", fov_depth, int_range(1, 64));
  }
};

struct TargetsConfig {
  int k = 1;
  template <class V>
  void visit(V& v) {
    v.field("k", k, int_range(1, 1 << 20));
  }
};

struct TeamConfig {
  int agents = 1;
  double p_drop = 0.0;   // probability that a teammate does not receive a broadcast
  double delay_s = 0.0;  // communication delay in simulated seconds
  template <class V>
  void visit(V& v) {
    v.field("agents", agents, int_range(1, 1024));
    v.field("p_drop", p_drop, real_range(0.0, 1.0));
    v.field("delay_s", delay_s, real_range(0.0, 1e9));
  }
};

struct CostConfig {
  double speed_mps = 1.0;
  double cell_size_m = 1.0;
  double sensing_s = 0.0;
  template <class V>
  void visit(V& v) {
    v.field("speed_mps", speed_mps, real_range(0.0, 1e9, /*lo_open=*/true));
    v.field("cell_size_m", cell_size_m, real_range(0.0, 1e9, /*lo_open=*/true));
    v.field("sensing_s", sensing_s, real_range(0.0, 1e9));
  }
};

struct RecoveryConfig {
  std::string rule = "probability";  // probability: p_i > 1/2; relative: mean > max(mean)/2
  template <class V>
  void visit(V& v) {
    v.field("rule", rule, one_of({"probability", "relative"}));
  }
};

struct EigConfig {
  std::string form = "gaussian";  // gaussian: sum of 1/2 log(1 + var/sigma^2); bernoulli: entropy drop of p_i
  template <class V>
  void visit(V& v) {
    v.field("form", form, one_of({"gaussian", "bernoulli"}));
  }
};

struct TsConfig {
  std::string sampler = "bernoulli";  // bernoulli: per-cell Bernoulli(p_i); gaussian: posterior draw > 1/2
  template <class V>
  void visit(V& v) {
    v.field("sampler", sampler, one_of({"bernoulli", "gaussian"}));
  }
};

struct CastConfig {
  int depth = 2;              // tree depth (actions per simulated plan inside the tree)
  int rollouts = 5000;        // simulations per decision (5000 in 1x16, 25000 in 8x8 in the paper)
  double exploration = 1.0;   // Pareto-UCB weight w
  std::string reward = "recovery";  // recovery: +-1 full-recovery indicator vs the sample; squared_error
  int rollout_depth = 0;      // random-policy steps past the tree depth
  std::string root = "uniform";     // uniform: random action on the root's Pareto front; weighted
  double root_weight = 1.0;   // weighted: maximise mean reward - root_weight * mean cost (per s)
  bool reuse_tree = false;    // keep the subtree of the action taken for the next decision
  template <class V>
  void visit(V& v) {
    v.field("depth", depth, int_range(1, 16));
    v.field("rollouts", rollouts, int_range(1, 100000000));
    v.field("exploration", exploration, real_range(0.0, 1e6));
    v.field("reward", reward, one_of({"recovery", "squared_error"}));
    v.field("rollout_depth", rollout_depth, int_range(0, 64));
    v.field("root", root, one_of({"uniform", "weighted"}));
    v.field("root_weight", root_weight, real_range(0.0, 1e9));
    v.field("reuse_tree", reuse_tree, any_bool());
  }
};

struct DataConfig {
  int episodes = 1000;         // episodes of the behaviour policy
  int steps = 16;              // team measurements per episode
  std::string out = "datasets/episodes.h5";
  int label_samples = 64;      // Monte Carlo samples per reward label
  std::string policy = "eig";  // behaviour policy (a registered name)
  template <class V>
  void visit(V& v) {
    v.field("episodes", episodes, int_range(1, 100000000));
    v.field("steps", steps, int_range(1, 100000));
    v.field("out", out, nonempty_string("a non-empty path"));
    v.field("label_samples", label_samples, int_range(1, 10000000));
    v.field("policy", policy, nonempty_string("a policy name"));
  }
};

struct LabelConfig {
  // The truth drawn for the reward label r_t: bernoulli = per-cell Bernoulli(p_i); gaussian = a
  // posterior draw binarised at 1/2 (paper-literal; almost never contains a target).
  std::string sampler = "bernoulli";
  template <class V>
  void visit(V& v) {
    v.field("sampler", sampler, one_of({"bernoulli", "gaussian"}));
  }
};

struct WindowsConfig {
  int horizon = 8;            // H: actions per plan window
  double gamma = 0.99;        // discount of the window return R_t
  double val_fraction = 0.1;  // share of episodes held out for validation (split by episode)
  template <class V>
  void visit(V& v) {
    v.field("horizon", horizon, int_range(1, 1024));
    v.field("gamma", gamma, real_range(0.0, 1.0));
    v.field("val_fraction", val_fraction, real_range(0.0, 0.9));
  }
};

// Networks (issue 4). Each section maps one to one onto a model's Options struct.
struct UNetConfig {
  int width = 32;                     // channels at the first level
  std::vector<int> multipliers = {1, 2};  // channels per level = width * multiplier; one halving between levels
  int time_dim = 32;                  // diffusion-step embedding size
  int state_dim = 64;                 // encoded belief size (FiLM condition = time + state)
  int groups = 8;                     // GroupNorm groups
  template <class V>
  void visit(V& v) {
    v.field("width", width, int_range(4, 1024));
    v.field("multipliers", multipliers, positive_int_list());
    v.field("time_dim", time_dim, int_range(4, 1024));
    v.field("state_dim", state_dim, int_range(4, 4096));
    v.field("groups", groups, int_range(1, 64));
  }
};

struct GatConfig {
  int dim = 32;    // node feature size inside the attention layers
  int heads = 4;   // attention heads (dim must be divisible by heads)
  int layers = 2;  // attention layers
  template <class V>
  void visit(V& v) {
    v.field("dim", dim, int_range(4, 1024));
    v.field("heads", heads, int_range(1, 64));
    v.field("layers", layers, int_range(1, 16));
  }
};

struct DiffusionConfig {
  int steps = 64;                    // T_diff, training steps of the noise schedule
  std::string schedule = "cosine";   // cosine (s = 0.008) | linear
  bool clip = true;                  // clamp predicted x0 to [-1, 1]
  // What the denoiser outputs: x0 (the clean plan; the paper's rho and Diffuser) or epsilon (the
  // noise; Diffusion Policy).
  std::string prediction = "x0";
  template <class V>
  void visit(V& v) {
    v.field("steps", steps, int_range(1, 10000));
    v.field("schedule", schedule, one_of({"cosine", "linear"}));
    v.field("clip", clip, any_bool());
    v.field("prediction", prediction, one_of({"x0", "epsilon"}));
  }
};

struct ModelConfig {
  std::string return_arch = "gat";  // return model nu: gat | unet
  UNetConfig unet;
  GatConfig gat;
  template <class V>
  void visit(V& v) {
    v.field("return_arch", return_arch, one_of({"gat", "unet"}));
    v.section("unet", unet);
    v.section("gat", gat);
  }
};

struct TrainConfig {
  // trajectory (rho; also Diffusion Policy with diffusion.prediction: epsilon) | return (nu) |
  // distance (d) | iql (twin Q, V and a softmax actor on transitions) | diffuser (joint
  // state-action frames, Janner et al.) | diffuser_value (its return model on noised joint plans)
  std::string model = "trajectory";
  std::string data = "datasets/episodes.h5";
  std::string out = "checkpoints/run";
  int steps = 2000;
  int batch = 64;
  double lr = 1e-3;
  double weight_decay = 1e-4;
  int warmup = 100;             // linear warm-up steps, then cosine decay to lr * lr_min_ratio
  double lr_min_ratio = 0.05;
  double grad_clip = 1.0;       // max global gradient norm (0 = off)
  double ema_decay = 0.995;     // with ema_power > 0: the most the warm-up decay reaches
  // > 0: Diffusion Policy's EMA warm-up, decay = 1 - (1 + k)^-ema_power at optimiser step k + 1.
  double ema_power = 0.0;
  double beta1 = 0.9, beta2 = 0.999;  // AdamW moment decays
  int log_every = 50;
  int val_every = 250;
  int val_windows = 2048;       // validation windows evaluated (a fixed seeded subset)
  int checkpoint_every = 500;
  bool noise_return = false;    // train nu on noised plans (paper: clean plans work better)
  // Data-parallel runs (RANK/WORLD_SIZE set): how long a rank waits for the others to join, and
  // for any collective, before it stops with an error naming the rank and the address.
  double dist_timeout_s = 300;
  template <class V>
  void visit(V& v) {
    v.field("model", model, one_of({"trajectory", "return", "distance", "iql", "diffuser", "diffuser_value"}));
    v.field("data", data, nonempty_string("a path to an episode file"));
    v.field("out", out, nonempty_string("a checkpoint folder"));
    v.field("steps", steps, int_range(1, 100000000));
    v.field("batch", batch, int_range(1, 1000000));
    v.field("lr", lr, real_range(0.0, 10.0, /*lo_open=*/true));
    v.field("weight_decay", weight_decay, real_range(0.0, 10.0));
    v.field("warmup", warmup, int_range(0, 100000000));
    v.field("lr_min_ratio", lr_min_ratio, real_range(0.0, 1.0));
    v.field("grad_clip", grad_clip, real_range(0.0, 1e9));
    v.field("ema_decay", ema_decay, real_range(0.0, 1.0));
    v.field("ema_power", ema_power, real_range(0.0, 100.0));
    v.field("beta1", beta1, real_range(0.0, 1.0));
    v.field("beta2", beta2, real_range(0.0, 1.0));
    v.field("log_every", log_every, int_range(1, 100000000));
    v.field("val_every", val_every, int_range(1, 100000000));
    v.field("val_windows", val_windows, int_range(1, 100000000));
    v.field("checkpoint_every", checkpoint_every, int_range(1, 100000000));
    v.field("noise_return", noise_return, any_bool());
    v.field("dist_timeout_s", dist_timeout_s, real_range(1.0, 86400.0));
  }
};

struct PlannerConfig {
  std::string trajectory = "checkpoints/1x16_sigma0.0625_trajectory";  // rho checkpoint (folder or file)
  std::string return_model = "checkpoints/1x16_sigma0.0625_return";    // nu checkpoint (key planner.return)
  std::string distance = "";           // d checkpoint, needed by cdas when lambda > 0 for guidance
  int samples = 1000;                  // N_diff plans per decision
  int horizon = 0;                     // H; 0 = the trajectory checkpoint's
  int steps = 32;                      // sampling steps (respaced from the training steps)
  // Guidance scale alpha of Algorithm 1: the posterior mean moves by alpha * Sigma_t * grad.
  // Diffuser's diffuser.scale is a different quantity (a step on x_t, n_guide_steps times per
  // sampling step, as in its code), so the two keys stay apart.
  double alpha = 10.0;
  double lambda = 0.0;                 // cost weight per metre of travel (cdas; das uses 0)
  std::string guidance = "posterior";  // posterior (Algorithm 1) | diffuser (steps on x_t) | none
  int n_guide_steps = 2;               // diffuser mode
  int t_stopgrad = 2;                  // diffuser mode: no guidance below this step
  // Threads that share one decision's plans (each denoises and guides a slice of the batch).
  // `cdas evaluate` already runs trials in parallel on `threads`: raise this with threads: 1.
  int workers = 1;
  template <class V>
  void visit(V& v) {
    v.field("trajectory", trajectory, nonempty_string("a checkpoint path"));
    v.field("return", return_model, nonempty_string("a checkpoint path"));
    v.field("distance", distance, Constraint<std::string>{[](const std::string&) { return true; }, "a checkpoint path or empty"});
    v.field("samples", samples, int_range(1, 10000000));
    v.field("horizon", horizon, int_range(0, 1024));
    v.field("steps", steps, int_range(1, 10000));
    v.field("alpha", alpha, real_range(0.0, 1e9));
    v.field("lambda", lambda, real_range(0.0, 1e9));
    v.field("guidance", guidance, one_of({"posterior", "diffuser", "none"}));
    v.field("n_guide_steps", n_guide_steps, int_range(1, 100));
    v.field("t_stopgrad", t_stopgrad, int_range(0, 10000));
    v.field("workers", workers, int_range(1, 256));
  }
};

// IQL (Kostrikov et al.) with discrete actions: training constants and the policy (key iql.*).
struct IqlConfig {
  std::string checkpoint = "checkpoints/8x8_sigma0.0625_iql";  // for the iql policy
  std::vector<int> hidden = {256, 256};  // MLP widths of Q1, Q2, V and the actor
  double expectile = 0.7;    // tau of the expectile loss on Q - V
  double temperature = 3.0;  // beta: advantage weight exp(beta * (Q - V))
  double max_weight = 100.0; // cap on the advantage weight
  double polyak = 0.005;     // target critics move this far toward the critics per step
  bool sample = false;       // policy: false = argmax of the actor, true = sample from it
  template <class V>
  void visit(V& v) {
    v.field("checkpoint", checkpoint, nonempty_string("a checkpoint path"));
    v.field("hidden", hidden, positive_int_list(65536, "[256, 256]"));
    v.field("expectile", expectile, real_range(0.0, 1.0, /*lo_open=*/true));
    v.field("temperature", temperature, real_range(0.0, 1e6));
    v.field("max_weight", max_weight, real_range(0.0, 1e12, /*lo_open=*/true));
    v.field("polyak", polyak, real_range(0.0, 1.0));
    v.field("sample", sample, any_bool());
  }
};

// Diffusion Policy (Chi et al.): a behaviour-cloned plan denoiser, no guidance (key diffusion_policy.*).
struct DiffusionPolicyConfig {
  std::string checkpoint = "checkpoints/8x8_sigma0.0625_diffusion_policy";
  int steps = 100;           // sampling steps (the checkpoint's training steps or fewer, respaced)
  int n_action_steps = 1;    // decoded actions executed before the next plan
  template <class V>
  void visit(V& v) {
    v.field("checkpoint", checkpoint, nonempty_string("a checkpoint path"));
    v.field("steps", steps, int_range(1, 10000));
    v.field("n_action_steps", n_action_steps, int_range(1, 1024));
  }
};

// Diffuser (Janner et al.): joint state-action plans guided by a value model on noised plans,
// with the guidance of its code (gradient steps on x_t before the mean) (key diffuser.*).
struct DiffuserConfig {
  std::string trajectory = "checkpoints/8x8_sigma0.0625_diffuser";   // train.model: diffuser
  std::string value = "checkpoints/8x8_sigma0.0625_diffuser_value";  // train.model: diffuser_value
  int samples = 64;          // plans per decision (Diffuser's batch_size 64)
  int steps = 32;            // sampling steps (respaced)
  double scale = 10.0;       // Diffuser's step x_t += scale * grad (0.1 in its code on returns in the hundreds; ours are O(1)); see planner.alpha
  int n_guide_steps = 2;
  int t_stopgrad = 2;        // no guidance below this step
  template <class V>
  void visit(V& v) {
    v.field("trajectory", trajectory, nonempty_string("a checkpoint path"));
    v.field("value", value, nonempty_string("a checkpoint path"));
    v.field("samples", samples, int_range(1, 10000000));
    v.field("steps", steps, int_range(1, 10000));
    v.field("scale", scale, real_range(0.0, 1e9));
    v.field("n_guide_steps", n_guide_steps, int_range(1, 100));
    v.field("t_stopgrad", t_stopgrad, int_range(0, 10000));
  }
};

struct EvalConfig {
  int trials = 20;
  int max_measurements = 16;
  std::vector<std::string> policies = {"eig", "ts", "random"};
  std::string out_dir = "runs/eval";
  bool plots = true;  // draw PNGs with /usr/bin/python3 + matplotlib when available
  // Policies are compared against this one by paired differences over the same trials; empty:
  // none. Hyper-parameters are chosen on tuning seeds (seed: 1), tables report test seeds (seed: 0).
  std::string reference = "eig";
  // Stop a trial at its first full recovery. The censored measurements and cost are unchanged;
  // the recovery curve (and its area) then counts a recovered trial as recovered from there on,
  // which is exact unless a later look would have lost the estimate. Saves most of a learned
  // planner's decisions.
  bool stop_at_recovery = false;
  template <class V>
  void visit(V& v) {
    v.field("trials", trials, int_range(1, 1000000));
    v.field("max_measurements", max_measurements, int_range(1, 1000000));
    v.field("policies", policies, nonempty_list());
    v.field("out_dir", out_dir, nonempty_string("a non-empty path"));
    v.field("plots", plots, any_bool());
    v.field("stop_at_recovery", stop_at_recovery, any_bool());
    v.field("reference", reference,
            Constraint<std::string>{[](const std::string&) { return true; }, "a policy name, or empty for none"});
  }
};

struct LimitsConfig {
  std::int64_t max_memory_mb = 8192;  // core/limits.h: kDefaultMaxMemoryMb
  template <class V>
  void visit(V& v) {
    v.field("max_memory_mb", max_memory_mb, int64_range(16, std::int64_t(1) << 30));
  }
};

struct Config {
  std::int64_t seed = 0;
  int threads = 0;  // 0 = all cores
  std::string device = "cpu";  // cpu | cuda | auto (CUDA when present, else CPU)
  GridConfig grid;
  SensingConfig sensing;
  TargetsConfig targets;
  TeamConfig team;
  CostConfig cost;
  RecoveryConfig recovery;
  EigConfig eig;
  TsConfig ts;
  CastConfig cast;
  DataConfig data;
  LabelConfig label;
  WindowsConfig windows;
  ModelConfig model;
  DiffusionConfig diffusion;
  TrainConfig train;
  PlannerConfig planner;
  IqlConfig iql;
  DiffusionPolicyConfig diffusion_policy;
  DiffuserConfig diffuser;
  EvalConfig eval;
  LimitsConfig limits;

  // Where the values came from, for error messages ("configs/x.yaml" or "defaults").
  std::string source = "defaults";

  template <class V>
  void visit(V& v) {
    v.field("seed", seed, int64_range(0, INT64_MAX));
    v.field("threads", threads, int_range(0, 4096));
    v.field("device", device, one_of({"cpu", "cuda", "auto"}));
    v.section("grid", grid);
    v.section("sensing", sensing);
    v.section("targets", targets);
    v.section("team", team);
    v.section("cost", cost);
    v.section("recovery", recovery);
    v.section("eig", eig);
    v.section("ts", ts);
    v.section("cast", cast);
    v.section("data", data);
    v.section("label", label);
    v.section("windows", windows);
    v.section("model", model);
    v.section("diffusion", diffusion);
    v.section("train", train);
    v.section("planner", planner);
    v.section("iql", iql);
    v.section("diffusion_policy", diffusion_policy);
    v.section("diffuser", diffuser);
    v.section("eval", eval);
    v.section("limits", limits);
  }

  // Checks that involve several keys; throws ConfigError naming them.
  void validate() const;
  // "rows x cols / fov_depth", for caches keyed by the world's shape.
  std::string grid_key() const {
    return std::to_string(grid.rows) + "x" + std::to_string(grid.cols) + "/" + std::to_string(sensing.fov_depth);
  }
  // Threads to use: `threads`, or all hardware threads when it is 0.
  int resolved_threads() const;
  // The resolved config as YAML that `--config` reads back to the same values.
  std::string to_yaml() const;
  // The resolved config as a JSON object (for results files).
  std::string to_json() const;
  // One line per key: "grid.rows = 1".
  std::string to_string() const;
};

// Reads `path` (empty = defaults only), applies `overrides` ("key.path=yaml-value"), validates.
// Throws ConfigError naming the file or the --set override, the key path and what was expected.
Config load_config(const std::string& path, const std::vector<std::string>& overrides = {});

// Reads a config from YAML text (for tests and for configs embedded in other files).
Config parse_config(const std::string& yaml_text, const std::string& source_name,
                    const std::vector<std::string>& overrides = {});

}  // namespace cdas
