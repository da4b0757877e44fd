#include "core/error.h"

namespace tomato {

std::string SourceLocation::str() const {
    if (line <= 0) return file;
    return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

std::string Diagnostic::str() const {
    return where.file.empty() ? "error: " + message : where.str() + ": error: " + message;
}

namespace {
std::string join(const std::vector<Diagnostic>& ds) {
    std::string out;
    for (const auto& d : ds) {
        if (!out.empty()) out += '\n';
        out += d.str();
    }
    return out;
}
}  // namespace

InputError::InputError(std::vector<Diagnostic> diagnostics)
    : std::runtime_error(join(diagnostics)), diagnostics_(std::move(diagnostics)) {}

InputError::InputError(const std::string& message)
    : std::runtime_error("error: " + message),
      diagnostics_{Diagnostic{SourceLocation{}, message}} {}

InputError InputError::locatedAt(const SourceLocation& at, const std::string& prefix) const {
    std::vector<Diagnostic> ds;
    for (const Diagnostic& d : diagnostics_)
        ds.push_back(d.where.line > 0 ? d : Diagnostic{at, prefix + d.message});
    return InputError(std::move(ds));
}

}  // namespace tomato
