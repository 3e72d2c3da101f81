// cdas view: the page from real traces, and what it refuses (view/view.h).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli.h"
#include "core/errors.h"
#include "core/files.h"
#include "temp_dir.h"
#include "view/view.h"

using namespace cdas;
namespace fs = std::filesystem;
using test_util::run_cli;
using test_util::temp_dir;

namespace {

// Two policies of a 2-agent team on 5x5, 3 trials: t.eig.jsonl and t.random.jsonl in `dir`.
void make_traces(const fs::path& dir) {
  const std::string args = "evaluate -q --set grid.rows=5 --set grid.cols=5 --set team.agents=2 --set targets.k=2 "
                           "--set eval.trials=3 --set eval.max_measurements=8 --set eval.policies=[eig,random] "
                           "--set eval.plots=false --set threads=1 --set eval.out_dir=" + (dir / "ev").string() +
                           " --trace " + (dir / "t.jsonl").string();
  ASSERT_EQ(run_cli(args, dir / "log"), 0) << read_file((dir / "log").string());
}

nlohmann::json page_data(const std::string& page) {
  const std::string open = "<script id=\"cdas-data\" type=\"application/json\">";
  const size_t a = page.find(open) + open.size(), b = page.find("</script>", a);
  return nlohmann::json::parse(page.substr(a, b - a));
}

std::string refusal(const std::vector<std::string>& traces, const std::string& out) {
  try {
    write_view(traces, out);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(View, APageOfTwoPoliciesHoldsEveryTrialAndTheTruth) {
  const fs::path dir = temp_dir("view_page");
  make_traces(dir);
  const std::string out = (dir / "page.html").string();
  const ViewSummary s = write_view({(dir / "t.eig.jsonl").string(), (dir / "t.random.jsonl").string()}, out);
  EXPECT_EQ(s.trials, 3);
  EXPECT_EQ(s.policies, (std::vector<std::string>{"eig", "random"}));
  const std::string page = read_file(out);
  EXPECT_EQ(page.size(), s.bytes);
  const auto data = page_data(page);
  EXPECT_EQ(data["trial_ids"], nlohmann::json::array({0, 1, 2}));
  const auto trial = nlohmann::json::parse(data["trials"]["1"][0].get<std::string>());
  EXPECT_EQ(trial["h"]["policy"], "eig");
  EXPECT_EQ(trial["h"]["targets"].size(), 2u);
  EXPECT_EQ(trial["m"].size(), trial["b"].size());
  EXPECT_EQ(trial["m"].size(), 8u);
  // A page replaces an earlier page, not someone else's file.
  write_view({(dir / "t.eig.jsonl").string()}, out);
  std::ofstream(dir / "notes.html") << "my notes";
  EXPECT_NE(refusal({(dir / "t.eig.jsonl").string()}, (dir / "notes.html").string()).find("not a page of cdas view"),
            std::string::npos);
  EXPECT_EQ(read_file((dir / "notes.html").string()), "my notes");
  fs::remove_all(dir);
}

TEST(View, ATraceWithoutHeadersOrOfOtherTrialsIsRefusedByName) {
  const fs::path dir = temp_dir("view_refusals");
  make_traces(dir);
  const std::string eig = (dir / "t.eig.jsonl").string();
  // The format before trial headers: measurement lines only, without "type".
  std::ifstream in(eig);
  std::ofstream old(dir / "old.jsonl");
  for (std::string line; std::getline(in, line);) {
    auto j = nlohmann::json::parse(line);
    if (j["type"] == "trial") continue;
    j.erase("type");
    old << j.dump() << "\n";
  }
  old.close();
  const std::string says = refusal({(dir / "old.jsonl").string()}, (dir / "p.html").string());
  EXPECT_NE(says.find("old.jsonl"), std::string::npos) << says;
  EXPECT_NE(says.find("regenerate it with cdas evaluate --trace"), std::string::npos) << says;
  // Another seed: other targets.
  ASSERT_EQ(run_cli("evaluate -q --set seed=5 --set grid.rows=5 --set grid.cols=5 --set team.agents=2 --set targets.k=2 "
                    "--set eval.trials=3 --set eval.max_measurements=8 --set eval.policies=[eig] --set eval.plots=false "
                    "--set eval.out_dir=" + (dir / "ev5").string() + " --trace " + (dir / "s5.jsonl").string(),
                    dir / "log"),
            0);
  EXPECT_NE(refusal({eig, (dir / "s5.jsonl").string()}, (dir / "p.html").string()).find("is not the trial of"),
            std::string::npos);
  std::ofstream(dir / "garbage.jsonl") << "{not json\n";
  EXPECT_NE(refusal({(dir / "garbage.jsonl").string()}, (dir / "p.html").string()).find("garbage.jsonl' line 1"),
            std::string::npos);
  EXPECT_NE(refusal({eig}, eig).find("is one of the traces"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "p.html"));
  // Through the command line: exit 2.
  EXPECT_EQ(run_cli("view " + (dir / "old.jsonl").string() + " -o " + (dir / "p.html").string(), dir / "log"), 2);
  fs::remove_all(dir);
}
