// `cdas view`: traces of `cdas evaluate --trace` as one self-contained HTML page (viewer.html, with
// the data inline: no server, no network) that replays a trial: the belief as a heat map, the true
// targets, each agent's path, the sensed cells and their observations, a timeline with the first
// recovery; several traces of the same trials side by side, synchronised by team measurement.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace cdas {

struct ViewSummary {
  std::vector<std::string> policies;
  int trials = 0;
  std::size_t bytes = 0;
};

// Reads the traces (each one policy's, of the same trials) and writes the page to `out`. Throws
// InputError naming the file and line of a trace that is not a cdas trace, one written before trial
// headers (with how to regenerate it), traces of different trials, or an `out` that exists and is
// not a page of cdas view.
ViewSummary write_view(const std::vector<std::string>& traces, const std::string& out);

}  // namespace cdas
