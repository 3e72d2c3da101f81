// The error file of torchrun's elastic agent: when a worker fails, the agent reads
// TORCHELASTIC_ERROR_FILE and prints its message as the root cause of the job's failure.
#pragma once

#include <string>

namespace cdas {

// Writes `message` to the file named by TORCHELASTIC_ERROR_FILE, in torchelastic's JSON form
// ({"message": {"message": ..., "extraInfo": {"py_callstack": ..., "timestamp": ...}}}). Does nothing
// when the variable is unset; never throws (the process is already failing).
void write_launcher_error_file(const std::string& message);

}  // namespace cdas
