// Episode files: behaviour-policy episodes with beliefs, costs and reward labels, in HDF5.
// Layout (E episodes in the file, T steps, n = rows*cols cells, Q = most cells one action senses,
// k targets, A actions); every dataset is chunked by episode and deflate-compressed:
//   action     [E,T,4] int32    row, col, dir, action id of team measurement t
//   agent      [E,T]   int32    which agent took it
//   cells      [E,T,Q] int32    sensed flat cell indices, -1 past the action's own cells
//   obs        [E,T,Q] float64  observations, same order (0 where cells is -1)
//   mean, var  [E,T+1,n] float32  the acting agent's belief before action t; index T: the team's after the last
//   position   [E,T+1] int32    the acting agent's cell before action t; index T: where the last action was taken
//   travel_s, sensing_s, time_s [E,T] float64  travel and sensing seconds of action t, completion time
//   reward     [E,T]   float32  reward label r_t (Monte Carlo, data.label_samples draws)
//   recovered  [E,T+1] uint8    full recovery of the pooled estimate after t measurements
//   targets    [E,k]   int32    true target cells
//   action_table [A,3] int32    row, col, dir of every action id; action_cells [A,Q] int32
// Root attributes: schema = "cdas.episodes", schema_version, config (resolved YAML), seed,
// grid_rows, grid_cols, fov_depth, sigma, steps, agents, targets_k, max_cells, episodes_total,
// first_episode, shard_index, shard_count, label_samples, label_sampler, policy; selection (only
// in a file that `cdas select` wrote: which episodes of its input it kept).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "datasets/data_config.h"
#include "sim/actions.h"

namespace cdas {

constexpr const char* kEpisodeSchema = "cdas.episodes";
constexpr std::int64_t kEpisodeSchemaVersion = 1;

// Shapes shared by every episode of a file.
struct EpisodeShape {
  int rows = 1, cols = 16, steps = 16, max_cells = 3, targets = 1;
  int cells() const { return rows * cols; }
};

// One episode, flattened row-major as in the file.
struct EpisodeRecord {
  std::vector<std::int32_t> action, agent, cells, position, targets;
  std::vector<double> obs, travel_s, sensing_s, time_s;
  std::vector<float> mean, var, reward;
  std::vector<std::uint8_t> recovered;
  void resize(const EpisodeShape& s);
};

// What identifies a file's content (everything in the attributes but the shard placement).
struct EpisodeFileInfo {
  EpisodeShape shape;
  std::string config_yaml;
  std::int64_t seed = 0;
  int fov_depth = 3;
  double sigma = 0;
  int agents = 1;
  std::int64_t episodes_total = 0;  // episodes of the whole (unsharded) dataset
  std::int64_t first_episode = 0;   // index of this file's first episode in the whole
  std::int64_t episodes = 0;        // episodes in this file
  int shard_index = 0, shard_count = 1;
  int label_samples = 0;
  std::string label_sampler, policy;
  // Which episodes a selection kept (cdas select); empty: every episode the policy ran.
  std::string selection;
};

// Writes a file under a temporary name; commit() renames it into place.
class EpisodeWriter {
 public:
  EpisodeWriter(const std::string& path, const EpisodeFileInfo& info, const ActionTable& actions);
  ~EpisodeWriter();
  void write(std::int64_t index_in_file, const EpisodeRecord& e);
  void commit();

 private:
  struct Impl;
  Impl* impl_;
};

// Opens and validates a file; loads every episode into memory.
class EpisodeFile {
 public:
  // Throws std::runtime_error naming the file and the problem: missing, not HDF5, truncated or
  // corrupt, wrong schema or version, inconsistent shapes, or an action table that does not
  // match the grid.
  static EpisodeFile open(const std::string& path);

  const std::string& path() const { return path_; }
  const EpisodeFileInfo& info() const { return info_; }
  const EpisodeShape& shape() const { return info_.shape; }
  std::int64_t episodes() const { return info_.episodes; }
  EpisodeRecord episode(std::int64_t i) const;
  // Whole-file arrays, [E, ...] row-major.
  const EpisodeRecord& all() const { return data_; }

 private:
  std::string path_;
  EpisodeFileInfo info_;
  EpisodeRecord data_;
};

// Refuses `out` as the file `command` writes (InputError naming both): a path that exists and is
// not a regular file (a device, a FIFO, a folder), one of `inputs`, or, unless `overwrite`, an
// existing file that is not a cdas episode file. An earlier episode file may be replaced.
void check_episode_output(const std::string& command, const std::string& out, const std::vector<std::string>& inputs,
                          bool overwrite);

// Joins shards of one dataset into `out`; they must share their config and together cover
// every episode exactly once. The result equals the file generated in one go.
void merge_episode_files(const std::vector<std::string>& inputs, const std::string& out, const ConfigParser& parse);

}  // namespace cdas
