#include "io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace tomato::io {

namespace {

// fsync of a file or a folder by name; false when it cannot be opened or synced.
bool syncPath(const std::string& path, bool folder) {
    const int fd = ::open(path.c_str(), folder ? O_RDONLY | O_DIRECTORY : O_RDONLY);
    if (fd < 0) return false;
    const bool ok = ::fsync(fd) == 0;
    ::close(fd);
    return ok;
}

}  // namespace

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& fill,
                         bool binary, bool durable) {
    namespace fs = std::filesystem;
    const std::string tmp = path + ".tmp";
    try {
        std::ofstream out(tmp, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
        if (!out) throw std::runtime_error("cannot open " + tmp + " for writing");
        fill(out);
        out.flush();
        if (!out) throw std::runtime_error("write to " + tmp + " failed (disk full?)");
        out.close();
        if (durable && !syncPath(tmp, false))
            throw std::runtime_error("cannot flush " + tmp + " to the disk");
        fs::rename(tmp, path);
        if (durable) {
            const fs::path parent = fs::path(path).parent_path();
            syncPath(parent.empty() ? std::string(".") : parent.string(), true);
        }
    } catch (...) {
        std::error_code ec;
        fs::remove(tmp, ec);
        throw;
    }
}

}  // namespace tomato::io
