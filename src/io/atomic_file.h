#pragma once
// Writes a file so that no reader ever sees it half-written: the content goes to a
// temporary file in the same folder, which is renamed over the target once complete
// (a bad run never leaves a half-written file).
#include <functional>
#include <ostream>
#include <string>

namespace tomato::io {

// Calls fill(stream); on success renames the temporary onto `path`. On any exception
// the temporary is removed and the exception propagates; `path` is untouched.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& fill,
                         bool binary = false);

}  // namespace tomato::io
