// `cdas select`: keeps the better episodes of an episode file, for planners that learn from their
// own data (generate with data.policy: das, keep the episodes that recovered early, train again).
// An episode is kept when its team first recovered every target within `recovered_within`
// measurements; the bound is given, or taken as the median first recovery of a reference file
// (for example the EIG episodes of the same setting), never-recovered episodes counted at steps + 1.
// Or, paired: an episode is kept when it recovered, and no later than the reference policy's
// episode on the same scenario (same seed and episode index: `cdas generate` draws each episode's
// targets and start from those alone), so that luck in the scenario is not what selects it.
// The kept episodes can be followed by every episode of another file (`append`, e.g. the
// teacher's data), so that a fine-tune sees both.
#pragma once

#include <cstdint>
#include <string>

#include "datasets/episodes.h"

namespace cdas {

struct EpisodeSelection {
  int recovered_within = 0;  // measurements; 0: from median_of
  std::string median_of;     // reference episode file whose median first recovery is the bound
  bool overwrite = false;    // replace an existing `out`
  std::string paired_with;   // reference episodes of the same seed: keep e if it recovered no later there
  std::string append;        // episodes written after the kept ones (same setting and steps)
};

struct SelectSummary {
  std::int64_t kept = 0, episodes = 0;
  int recovered_within = 0;
  double reference_median = 0;  // of median_of's episodes; 0 when the bound was given
  std::int64_t appended = 0;     // episodes of `append` after the kept ones
};

// First t in 1..steps with the team recovered after t measurements; steps + 1 if none.
int first_recovery(const EpisodeFile& file, std::int64_t episode);

// Median of first_recovery over a file's episodes.
double median_first_recovery(const EpisodeFile& file);

// Writes the kept episodes of `in` to `out` as a dataset of their own (episodes 0..kept-1, in
// their input order; attribute `selection` says what was kept from what). Throws InputError when
// nothing is kept, when `in` and `out` are the same file, when `out` exists and overwrite is false,
// when not exactly one of recovered_within, median_of and paired_with is given, or when a reference
// or the appended file does not match the input (grid, targets; for paired_with also the seed, the
// steps and the episodes; for append every shape); `out` is written under a temporary name and renamed.
SelectSummary select_episodes(const std::string& in, const std::string& out, const EpisodeSelection& selection);

}  // namespace cdas
