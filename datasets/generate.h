// `cdas generate`: episodes of the behaviour policy (EIG by default) with reward labels, written
// to one HDF5 file. Episode e is seeded from (seed, e) alone, so a file is the same for any
// thread count and shards are disjoint parts of the same dataset.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "datasets/data_config.h"
#include "datasets/episodes.h"
#include "sim/policy.h"

namespace cdas {

struct GenerateOptions {
  int shard_index = 0;
  int shard_count = 1;
  std::string out;  // empty: data.out (with ".shard<i>of<N>" before the extension when sharded)
  bool progress = true;
  bool overwrite = false;  // replace an existing file that is not a cdas episode file
  // Called after every block of episodes is written (from the calling thread).
  std::function<void(std::int64_t done, std::int64_t total)> on_episode;
};

struct GenerateSummary {
  std::string path;
  std::int64_t first_episode = 0, episodes = 0;
  double seconds = 0;
  double mean_reward = 0;
  double recovered_at_end = 0;  // fraction of episodes fully recovered after the last step
};

// Parses "i/N" (0 <= i < N); throws ConfigError naming the flag otherwise.
void parse_shard(const std::string& text, int& index, int& count);

std::string shard_path(const std::string& out, int index, int count);

// Simulates one episode and fills `record` (exposed for tests).
void simulate_episode(const DataLayerConfig& config, const PolicyRegistry& registry, const ActionTable& actions,
                      std::int64_t episode, EpisodeRecord& record);

GenerateSummary generate_episodes(const DataLayerConfig& config, const PolicyRegistry& registry, const GenerateOptions& options);

}  // namespace cdas
