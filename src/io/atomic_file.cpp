#include "io/atomic_file.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace tomato::io {

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& fill,
                         bool binary) {
    namespace fs = std::filesystem;
    const std::string tmp = path + ".tmp";
    try {
        std::ofstream out(tmp, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
        if (!out) throw std::runtime_error("cannot open " + tmp + " for writing");
        fill(out);
        out.flush();
        if (!out) throw std::runtime_error("write to " + tmp + " failed (disk full?)");
        out.close();
        fs::rename(tmp, path);
    } catch (...) {
        std::error_code ec;
        fs::remove(tmp, ec);
        throw;
    }
}

}  // namespace tomato::io
