#include "datasets/select.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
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

SelectSummary select_episodes(const std::string& in, const std::string& out, const EpisodeSelection& sel) {
  if (same_file(in, out)) throw InputError("select: the output '" + out + "' is the input file; write to a new file");
  if (!sel.overwrite && std::filesystem::exists(out))
    throw InputError("select: '" + out + "' exists; choose a new file or pass --overwrite");
  const EpisodeFile file = EpisodeFile::open(in);
  SelectSummary summary;
  summary.episodes = file.episodes();
  summary.recovered_within = sel.recovered_within;
  std::string bound = std::to_string(sel.recovered_within);
  if (sel.recovered_within <= 0) {
    if (sel.median_of.empty()) throw InputError("select: give --recovered-within N (N >= 1) or --median-of FILE");
    const EpisodeFile ref = EpisodeFile::open(sel.median_of);
    if (ref.shape().rows != file.shape().rows || ref.shape().cols != file.shape().cols ||
        ref.shape().targets != file.shape().targets)
      throw InputError("select: the reference '" + sel.median_of + "' is another setting than '" + in + "' (grid " +
                       std::to_string(ref.shape().rows) + "x" + std::to_string(ref.shape().cols) + ", k " +
                       std::to_string(ref.shape().targets) + ")");
    summary.reference_median = median_first_recovery(ref);
    summary.recovered_within = static_cast<int>(std::floor(summary.reference_median));
    bound = std::to_string(summary.recovered_within) + " (the median first recovery of '" + sel.median_of + "', " +
            std::to_string(summary.reference_median) + ")";
  }
  std::vector<std::int64_t> kept;
  for (std::int64_t e = 0; e < file.episodes(); ++e)
    if (first_recovery(file, e) <= summary.recovered_within) kept.push_back(e);
  summary.kept = static_cast<std::int64_t>(kept.size());
  if (kept.empty())
    throw InputError("select: no episode of '" + in + "' recovered within " + bound + " measurements; nothing to write");

  EpisodeFileInfo info = file.info();
  info.first_episode = 0;
  info.shard_index = 0;
  info.shard_count = 1;
  info.episodes = info.episodes_total = summary.kept;
  info.selection = (info.selection.empty() ? "" : info.selection + "; then ") + "kept " + std::to_string(summary.kept) +
                   " of " + std::to_string(summary.episodes) + " episodes of '" + in + "' recovered within " + bound +
                   " measurements";
  const ActionTable actions(Grid{info.shape.rows, info.shape.cols}, info.fov_depth);
  EpisodeWriter writer(out, info, actions);
  for (size_t k = 0; k < kept.size(); ++k) writer.write(static_cast<std::int64_t>(k), file.episode(kept[k]));
  writer.commit();
  return summary;
}

}  // namespace cdas
