// The planner's config sections: the guided diffusion planner (planner.*), Diffusion Policy
// (diffusion_policy.*) and Diffuser (diffuser.*).
#pragma once

#include <string>
#include <vector>

#include "models/model_config.h"

namespace cdas {

// planner.sampler's names, in the order of SamplerKind (planner/guided_sampler.h).
inline const std::vector<std::string> kSamplerNames{"ancestral", "ddim"};

// planner.das / planner.cdas: one planner's own sampling steps, sampler and guidance scale, where
// the two were tuned apart (CD-AS kept its quality at 8 steps where D-AS did not). 0 / empty / -1
// = the shared planner.steps / planner.sampler / planner.alpha.
struct PlannerPolicyOverrides {
  int steps = 0;
  double alpha = -1.0;
  // The ranking weights of this planner; -1 takes the shared planner.* value.
  double return_weight = -1.0;
  double gain_weight = -1.0;
  double gain_discount = -1.0;
  double rollout_weight = -1.0;
  std::string sampler;  // empty: the shared planner.sampler
  double eta = -1.0;
  template <class V>
  void visit(V& v) {
    v.field("steps", steps, int_range(0, 10000),
            "this planner's sampling steps; 0 = planner.steps");
    v.field("sampler", sampler, one_of_or_empty(kSamplerNames, "planner.sampler"),
            "this planner's sampler; empty = planner.sampler");
    v.field("eta", eta, or_shared("planner.eta", 1.0, "1"),
            "this planner's DDIM eta; -1 = planner.eta");
    v.field("alpha", alpha, or_shared("planner.alpha", 1e9, "1e9"),
            "this planner's guidance scale; -1 = planner.alpha");
    v.field("return_weight", return_weight, or_shared("planner.return_weight", 1e9, "1e9"),
            "this planner's weight of the return model in a plan's score; -1 = shared");
    v.field("gain_weight", gain_weight, or_shared("planner.gain_weight", 1e9, "1e9"),
            "this planner's weight of the plan's information gain; -1 = shared");
    v.field("gain_discount", gain_discount, or_shared("planner.gain_discount", 1.0, "1"),
            "this planner's discount of the h-th action's gain; -1 = shared");
    v.field("rollout_weight", rollout_weight, or_shared("planner.rollout_weight", 1e9, "1e9"),
            "this planner's weight of the rollout value; -1 = shared");
  }

 private:
  static Constraint<double> or_shared(const std::string& key, double most, const std::string& most_text) {
    return Constraint<double>{[most](const double& a) { return a == -1.0 || (a >= 0.0 && a <= most); },
                              "-1 (" + key + ") or a number in [0, " + most_text + "]"};
  }
};

struct PlannerConfig {
  std::string trajectory = "checkpoints/1x16_sigma0.0625_trajectory";  // rho checkpoint (folder or file)
  std::string return_model = "checkpoints/1x16_sigma0.0625_return";    // nu checkpoint (key planner.return)
  std::string distance = "";           // d checkpoint, needed by cdas when lambda > 0 for guidance
  int samples = 1000;                  // N_diff plans per decision
  int horizon = 0;                     // H; 0 = the trajectory checkpoint's
  int steps = 32;                      // sampling steps (respaced from the training steps)
  std::string sampler = "ancestral";   // ancestral (DDPM on the kept steps) | ddim
  double eta = 0.0;                    // ddim only: share of the ancestral noise (0 = none after x_T, 1 = ancestral)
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
  // Which first action is executed: 0 = the best-scored plan's (Algorithm 1); K >= 1 = the first
  // action most of the K best-scored plans share (ties: the better plan's), so that one plan the
  // return model over-rates cannot decide alone (measured in docs/results.md: a tie on 8x8).
  int vote_top = 0;
  // What the decoded plans are ranked by: return_weight * nu + gain_weight * (the plan's expected
  // information gain under the agent's belief, in nats, closed form; gain_form as eig.form) -
  // lambda * travel. 1 / 0 is Algorithm 1; 0 / 1 ranks by the belief alone (docs/results.md).
  // Only the ranking changes: the plans are still sampled with nu's guidance at alpha.
  double return_weight = 1.0;
  double gain_weight = 0.0;
  std::string gain_form = "bernoulli";
  double gain_discount = 1.0;  // the h-th action's marginal gain counts gain_discount^h (0: the first action's alone)
  // ... - rollout_weight * (the expected measurements to recovery when the plan's first action is
  // taken and greedy EIG follows, over rollout.samples belief draws: policies/rollout.h). It values
  // what later observations make possible, which neither nu nor the plan's gain does.
  double rollout_weight = 0.0;
  PlannerPolicyOverrides das;
  PlannerPolicyOverrides cdas;

  // The steps and alpha one planner uses, and the key each came from (for error messages).
  int steps_for(bool cost_aware) const {
    const int own = (cost_aware ? cdas : das).steps;
    return own > 0 ? own : steps;
  }
  // A planner's own value of an override (-1 = unset) or else the shared key's.
  double own_or_shared(double PlannerPolicyOverrides::*key, double shared, bool cost_aware) const {
    const double own = (cost_aware ? cdas : das).*key;
    return own >= 0.0 ? own : shared;
  }
  const std::string& sampler_for(bool cost_aware) const {
    const std::string& own = (cost_aware ? cdas : das).sampler;
    return own.empty() ? sampler : own;
  }
  double eta_for(bool cost_aware) const { return own_or_shared(&PlannerPolicyOverrides::eta, eta, cost_aware); }
  double alpha_for(bool cost_aware) const { return own_or_shared(&PlannerPolicyOverrides::alpha, alpha, cost_aware); }
  double return_weight_for(bool cost_aware) const {
    return own_or_shared(&PlannerPolicyOverrides::return_weight, return_weight, cost_aware);
  }
  double gain_weight_for(bool cost_aware) const {
    return own_or_shared(&PlannerPolicyOverrides::gain_weight, gain_weight, cost_aware);
  }
  double gain_discount_for(bool cost_aware) const {
    return own_or_shared(&PlannerPolicyOverrides::gain_discount, gain_discount, cost_aware);
  }
  double rollout_weight_for(bool cost_aware) const {
    return own_or_shared(&PlannerPolicyOverrides::rollout_weight, rollout_weight, cost_aware);
  }
  std::string steps_key(bool cost_aware) const {
    return (cost_aware ? cdas : das).steps > 0 ? std::string("planner.") + (cost_aware ? "cdas" : "das") + ".steps"
                                               : "planner.steps";
  }

  template <class V>
  void visit(V& v) {
    v.field("trajectory", trajectory, nonempty_string("a checkpoint path"),
            "trajectory model ρθ (checkpoint or bundle)");
    v.field("return", return_model, nonempty_string("a checkpoint path"),
            "return model νψ (checkpoint or bundle)");
    v.field("distance", distance, Constraint<std::string>{[](const std::string&) { return true; }, "a checkpoint path or empty"},
            "distance model dφ (checkpoint or bundle); empty = none");
    v.field("samples", samples, int_range(1, 10000000),
            "plans sampled per decision N");
    v.field("horizon", horizon, int_range(0, 1024),
            "plan length H; 0 = the model's");
    v.field("steps", steps, int_range(1, 10000),
            "sampling steps (respaced from the training steps)");
    v.field("sampler", sampler, one_of(kSamplerNames),
            "ancestral or ddim");
    v.field("eta", eta, real_range(0.0, 1.0),
            "DDIM eta (0 = deterministic)");
    v.field("alpha", alpha, real_range(0.0, 1e9),
            "guidance scale α");
    v.field("lambda", lambda, real_range(0.0, 1e9),
            "CD-AS: travel weight λ, per metre");
    v.field("guidance", guidance, one_of({"posterior", "diffuser", "none"}),
            "posterior (Algorithm 1), diffuser (Diffuser-style) or none");
    v.field("n_guide_steps", n_guide_steps, int_range(1, 100),
            "guidance gradient steps per sampling step");
    v.field("t_stopgrad", t_stopgrad, int_range(0, 10000),
            "no guidance below this diffusion step");
    v.field("workers", workers, int_range(1, 256),
            "threads sharing one decision's plans and its rollout ranking");
    v.field("vote_top", vote_top, int_range(0, 10000000),
            "execute the first action most of the K best plans share; 0 = the best plan's");
    v.field("return_weight", return_weight, real_range(0.0, 1e9),
            "weight of the return model νψ in a plan's score");
    v.field("gain_weight", gain_weight, real_range(0.0, 1e9),
            "weight of the plan's expected information gain under the belief");
    v.field("gain_form", gain_form, one_of(kEigFormNames),
            "gain of the plan score: gaussian or bernoulli");
    v.field("gain_discount", gain_discount, real_range(0.0, 1.0),
            "weight gain_discount^h of the h-th action's gain");
    v.field("rollout_weight", rollout_weight, real_range(0.0, 1e9),
            "weight of the rollout value of the plan's first action");
    v.section("das", das);
    v.section("cdas", cdas);
  }
};

// Diffusion Policy (Chi et al.): a behaviour-cloned plan denoiser, no guidance (key diffusion_policy.*).
struct DiffusionPolicyConfig {
  std::string checkpoint = "checkpoints/8x8_sigma0.0625_diffusion_policy";
  int steps = 100;           // sampling steps (the checkpoint's training steps or fewer, respaced)
  int n_action_steps = 1;    // decoded actions executed before the next plan
  template <class V>
  void visit(V& v) {
    v.field("checkpoint", checkpoint, nonempty_string("a checkpoint path"),
            "Diffusion Policy: checkpoint to act with");
    v.field("steps", steps, int_range(1, 10000),
            "Diffusion Policy: sampling steps");
    v.field("n_action_steps", n_action_steps, int_range(1, 1024),
            "Diffusion Policy: actions executed per sample");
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
    v.field("trajectory", trajectory, nonempty_string("a checkpoint path"),
            "Diffuser: joint state-action model");
    v.field("value", value, nonempty_string("a checkpoint path"),
            "Diffuser: value model");
    v.field("samples", samples, int_range(1, 10000000),
            "Diffuser: plans per decision");
    v.field("steps", steps, int_range(1, 10000),
            "Diffuser: sampling steps");
    v.field("scale", scale, real_range(0.0, 1e9),
            "Diffuser: guidance scale");
    v.field("n_guide_steps", n_guide_steps, int_range(1, 100),
            "Diffuser: guidance steps per sampling step");
    v.field("t_stopgrad", t_stopgrad, int_range(0, 10000),
            "Diffuser: no guidance below this diffusion step");
  }
};

struct PlannerLayerConfig : virtual ModelLayerConfig {
  PlannerLayerConfig() = default;
  PlannerLayerConfig(const PlannerLayerConfig&) = default;  // copied, never moved (see CoreLayerConfig)
  PlannerLayerConfig& operator=(const PlannerLayerConfig&) = default;
  PlannerConfig planner;
  DiffusionPolicyConfig diffusion_policy;
  DiffuserConfig diffuser;
};

}  // namespace cdas
