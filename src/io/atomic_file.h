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
// durable: the temporary is flushed to the disk (fsync) before the rename and the folder
// after it, so that a power cut leaves the old file or the new one, never an empty one
// (checkpoints; frame files skip it, since an fsync per frame costs milliseconds).
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& fill,
                         bool binary = false, bool durable = false);

}  // namespace tomato::io
