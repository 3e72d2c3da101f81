// The whole configuration a YAML file describes: every layer's sections, composed. Code in a
// layer takes that layer's config (SimLayerConfig, ..., PlannerLayerConfig; each a base of
// Config), so a new key recompiles its layer and those above, not the ones below.
#pragma once

#include <string>
#include <vector>

#include "eval/eval_config.h"
#include "planner/planner_config.h"
#include "trainers/train_config.h"

namespace cdas {

struct Config final : TrainLayerConfig, PlannerLayerConfig, EvalLayerConfig {
  // Every key, in file order.
  void visit(ConfigVisitor& v) override {
    visit_core_keys(v);
    v.section("grid", grid);
    v.section("sensing", sensing);
    v.section("targets", targets);
    v.section("team", team);
    v.section("cost", cost);
    v.section("recovery", recovery);
    v.section("eig", eig);
    v.section("ts", ts);
    v.section("cast", cast);
    v.section("rollout", rollout);
    v.section("lookahead", lookahead);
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
    visit_core_limits(v);
  }
  void validate() const override {
    validate_sim();
    validate_data();
    validate_eval();
  }
};

// Reads `path` (empty = defaults only), applies `overrides` ("key.path=yaml-value"), validates.
// Throws ConfigError naming the file or the --set override, the key path and what was expected.
Config load_config(const std::string& path, const std::vector<std::string>& overrides = {});

// Reads a config from YAML text (for tests and for configs embedded in other files).
Config parse_config(const std::string& yaml_text, const std::string& source_name,
                    const std::vector<std::string>& overrides = {});

// parse_config as a ConfigParser (core/config_fields.h), for the merges of the layers below.
ConfigParser config_parser();

}  // namespace cdas
