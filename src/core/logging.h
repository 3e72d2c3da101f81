#pragma once

namespace cdas {
// verbosity: -1 quiet (warnings and errors), 0 info, 1 debug, 2+ trace. Logs go to stderr.
void init_logging(int verbosity);
}  // namespace cdas
