// docs/extending.md's worked examples, built and run: the policy it adds, registered beside the
// shipped ones and evaluated on the setting it adds; and the doc's code blocks are these files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "config/config.h"
#include "eval/evaluate.h"
#include "max_variance_policy.h"
#include "policies/builtin.h"

using namespace cdas;
namespace fs = std::filesystem;

namespace {
std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

TEST(Extending, TheExamplePolicyRunsOnTheExampleSetting) {
  PolicyRegistry registry;
  register_search_policies(registry);
  register_max_variance_policy(registry);
  const Config c = load_config((fs::path(CDAS_SOURCE_DIR) / "tests/extending/setting.yaml").string());
  EXPECT_EQ(c.grid.rows, 6);
  EXPECT_EQ(c.team.agents, 2);
  EXPECT_EQ(c.sensing.sigma, 0.0625);  // from the base
  EvaluateOptions o;
  o.progress = false;
  const auto out = evaluate_policies(c, registry, o);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].policy, "max_variance");
  EXPECT_EQ(out[0].trials.size(), 4u);
}

// Where the belief is flat, every action of a full wedge ties on variance; after one look, the
// sensed cells' variance drops, so the policy turns to cells not yet seen.
TEST(Extending, TheExamplePolicyAvoidsWhatItHasJustSensed) {
  const ActionTable actions(Grid{6, 6}, 3);
  KalmanBelief belief(36, 0.0625);
  const CostModel cost;
  Rng rng(1);
  MaxVariancePolicy p;
  const int first = p.decide(AgentView{actions, belief, cost}, rng);
  const CellSpan seen = actions.cells(first);
  std::vector<double> y(static_cast<size_t>(seen.size), 0.0);
  belief.update(seen, y.data());
  const int second = p.decide(AgentView{actions, belief, cost}, rng);
  EXPECT_NE(first, second);
  double before = 0, after = 0;  // the second look senses more unseen variance than repeating the first
  for (int i = 0; i < seen.size; ++i) before += belief.var()[seen[i]];
  const CellSpan next = actions.cells(second);
  for (int i = 0; i < next.size; ++i) after += belief.var()[next[i]];
  EXPECT_GT(after, before);
}

TEST(Extending, TheDocShowsTheseFiles) {
  const fs::path src = CDAS_SOURCE_DIR;
  const std::string doc = slurp(src / "docs/extending.md");
  for (const char* f : {"tests/extending/max_variance_policy.h", "tests/extending/setting.yaml", "tests/extending/mean_gain_return.h"})
    EXPECT_NE(doc.find(slurp(src / f)), std::string::npos) << "docs/extending.md does not show " << f << " as it is";
}
