#include "datasets/select.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <vector>

#include "core/errors.h"

namespace cdas {

int first_recovery(const EpisodeFile& file, std::int64_t episode) {
  const int T = file.shape().steps;
  const auto& recovered = file.all().recovered;
  const size_t row = static_cast<size_t>(episode) * static_cast<size_t>(T + 1);
  for (int t = 1; t <= T; ++t)
    if (recovered[row + static_cast<size_t>(t)]) return t;
  return T + 1;
}

double median_first_recovery(const EpisodeFile& file) {
  std::vector<int> firsts(static_cast<size_t>(file.episodes()));
  for (std::int64_t e = 0; e < file.episodes(); ++e) firsts[static_cast<size_t>(e)] = first_recovery(file, e);
  if (firsts.empty()) throw InputError("episode file '" + file.path() + "': no episodes to take a median of");
  std::sort(firsts.begin(), firsts.end());
  const size_t m = firsts.size() / 2;
  return firsts.size() % 2 ? firsts[m] : 0.5 * (firsts[m - 1] + firsts[m]);
}

namespace {

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  return std::filesystem::exists(b, ec) && std::filesystem::equivalent(a, b, ec);
}

}  // namespace

namespace {

void check_same_setting(const EpisodeFile& ref, const EpisodeFile& file, const std::string& what) {
  if (ref.shape().rows != file.shape().rows || ref.shape().cols != file.shape().cols ||
      ref.shape().targets != file.shape().targets || ref.info().agents != file.info().agents)
    throw InputError("select: the " + what + " '" + ref.path() + "' is another setting than '" + file.path() + "' (grid " +
                     std::to_string(ref.shape().rows) + "x" + std::to_string(ref.shape().cols) + ", k " +
                     std::to_string(ref.shape().targets) + ", J " + std::to_string(ref.info().agents) + " against " +
                     std::to_string(file.shape().rows) + "x" + std::to_string(file.shape().cols) + ", k " +
                     std::to_string(file.shape().targets) + ", J " + std::to_string(file.info().agents) + ")");
}

// The kept episodes of `file`: those that recovered no later than the same scenario in `ref`.
std::vector<std::int64_t> paired_keep(const EpisodeFile& file, const EpisodeFile& ref) {
  check_same_setting(ref, file, "paired reference");
  const auto& a = file.info();
  const auto& b = ref.info();
  if (a.seed != b.seed)
    throw InputError("select: the paired reference '" + ref.path() + "' has seed " + std::to_string(b.seed) + ", '" +
                     file.path() + "' seed " + std::to_string(a.seed) + "; generate it with the same seed");
  if (a.shape.steps != b.shape.steps)
    throw InputError("select: the paired reference '" + ref.path() + "' has " + std::to_string(b.shape.steps) +
                     " steps, '" + file.path() + "' " + std::to_string(a.shape.steps));
  if (!a.selection.empty() || !b.selection.empty())
    throw InputError("select: a paired selection needs episodes as generated; '" +
                     (a.selection.empty() ? ref.path() : file.path()) + "' is itself a selection");
  if (a.first_episode < b.first_episode || a.first_episode + a.episodes > b.first_episode + b.episodes)
    throw InputError("select: the paired reference '" + ref.path() + "' holds episodes " + std::to_string(b.first_episode) +
                     ".." + std::to_string(b.first_episode + b.episodes - 1) + ", not all of " +
                     std::to_string(a.first_episode) + ".." + std::to_string(a.first_episode + a.episodes - 1));
  std::vector<std::int64_t> kept;
  const int T = a.shape.steps;
  for (std::int64_t e = 0; e < file.episodes(); ++e) {
    const int t = first_recovery(file, e);
    if (t <= T && t <= first_recovery(ref, a.first_episode - b.first_episode + e)) kept.push_back(e);
  }
  return kept;
}

}  // namespace

SelectSummary select_episodes(const std::string& in, const std::string& out, const EpisodeSelection& sel) {
  if (same_file(in, out)) throw InputError("select: the output '" + out + "' is the input file; write to a new file");
  if (!sel.append.empty() && same_file(sel.append, out))
    throw InputError("select: the output '" + out + "' is the appended file; write to a new file");
  if (!sel.overwrite && std::filesystem::exists(out))
    throw InputError("select: '" + out + "' exists; choose a new file or pass --overwrite");
  check_episode_output("select", out, {in, sel.append, sel.median_of, sel.paired_with}, true);
  const int rules = (sel.recovered_within > 0) + !sel.median_of.empty() + !sel.paired_with.empty();
  if (rules != 1)
    throw InputError(std::string("select: give exactly one of --recovered-within N (N >= 1), --median-of FILE and "
                                 "--paired-with FILE") + (rules ? "" : " (none was given)"));
  const EpisodeFile file = EpisodeFile::open(in);
  SelectSummary summary;
  summary.episodes = file.episodes();
  summary.recovered_within = sel.recovered_within;
  std::string bound = std::to_string(sel.recovered_within);
  std::vector<std::int64_t> kept;
  std::string rule;
  if (!sel.paired_with.empty()) {
    kept = paired_keep(file, EpisodeFile::open(sel.paired_with));
    rule = "recovered no later than the same scenario's episode of '" + sel.paired_with + "'";
  } else {
    if (sel.recovered_within <= 0) {
      const EpisodeFile ref = EpisodeFile::open(sel.median_of);
      check_same_setting(ref, file, "reference");
      summary.reference_median = median_first_recovery(ref);
      summary.recovered_within = static_cast<int>(std::floor(summary.reference_median));
      bound = std::to_string(summary.recovered_within) + " (the median first recovery of '" + sel.median_of + "', " +
              std::to_string(summary.reference_median) + ")";
    }
    for (std::int64_t e = 0; e < file.episodes(); ++e)
      if (first_recovery(file, e) <= summary.recovered_within) kept.push_back(e);
    rule = "recovered within " + bound + " measurements";
  }
  summary.kept = static_cast<std::int64_t>(kept.size());
  if (kept.empty()) throw InputError("select: no episode of '" + in + "' " + rule + "; nothing to write");
  std::optional<EpisodeFile> extra;
  if (!sel.append.empty()) {
    extra.emplace(EpisodeFile::open(sel.append));
    const auto &x = extra->info(), &f = file.info();
    check_same_setting(*extra, file, "appended file");
    if (x.shape.steps != f.shape.steps || x.shape.max_cells != f.shape.max_cells || x.fov_depth != f.fov_depth)
      throw InputError("select: the appended file '" + sel.append + "' has " + std::to_string(x.shape.steps) +
                       " steps and fov_depth " + std::to_string(x.fov_depth) + ", '" + in + "' " +
                       std::to_string(f.shape.steps) + " and " + std::to_string(f.fov_depth));
    summary.appended = extra->episodes();
  }

  EpisodeFileInfo info = file.info();
  info.first_episode = 0;
  info.shard_index = 0;
  info.shard_count = 1;
  info.episodes = info.episodes_total = summary.kept + summary.appended;
  info.selection = (info.selection.empty() ? "" : info.selection + "; then ") + "kept " + std::to_string(summary.kept) +
                   " of " + std::to_string(summary.episodes) + " episodes of '" + in + "' " + rule;
  if (extra) info.selection += ", then all " + std::to_string(summary.appended) + " episodes of '" + sel.append + "'";
  const ActionTable actions(Grid{info.shape.rows, info.shape.cols}, info.fov_depth);
  EpisodeWriter writer(out, info, actions);
  for (size_t k = 0; k < kept.size(); ++k) writer.write(static_cast<std::int64_t>(k), file.episode(kept[k]));
  for (std::int64_t k = 0; k < summary.appended; ++k) writer.write(summary.kept + k, extra->episode(k));
  writer.commit();
  return summary;
}

}  // namespace cdas
