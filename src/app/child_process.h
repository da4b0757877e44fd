#pragma once
// Runs another program (GNU parallel, sbatch) without a shell: argv as given, so no
// path or value is ever interpreted by /bin/sh. Returns its exit status (128 + signal
// when killed; 127 when it cannot be started); `captured`, when given, receives its
// standard output.
#include <string>
#include <vector>

namespace tomato::app {

int runProgram(const std::vector<std::string>& argv, std::string* captured = nullptr);

// The word quoted for a POSIX shell (the job files that parallel and Slurm run).
std::string shellQuote(const std::string& word);

}  // namespace tomato::app
