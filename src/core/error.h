#pragma once
// Errors a user can act on. Every module throws these; the command line and the studio
// catch them (docs/architecture.md, conventions). InputError maps to exit status 2 (bad scene or
// file), InstabilityError to exit status 3 (a run blew up; see report.json).
#include <stdexcept>
#include <string>
#include <vector>

namespace tomato {

// A position in a source file, 1-based, as Bison's locations give it.
struct SourceLocation {
    std::string file;
    int line = 0;
    int column = 0;
    std::string str() const;  // "file:line:col" (or "file" when line is 0)
};

// One diagnostic: "file:line:col: error: message".
struct Diagnostic {
    SourceLocation where;
    std::string message;
    std::string str() const;
};

// Bad input: a scene, a mesh, a map, a command-line value. Carries every diagnostic
// found, so the user can fix them all in one go.
class InputError : public std::runtime_error {
  public:
    explicit InputError(std::vector<Diagnostic> diagnostics);
    explicit InputError(const std::string& message);  // no location (e.g. a CLI value)
    const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }
    // The same error with each diagnostic that has no location put at `at`, its message
    // prefixed (what it is about: `cloth "hanky": `); located ones stay as they are. For
    // errors of modules that know nothing of the scene file.
    InputError locatedAt(const SourceLocation& at, const std::string& prefix) const;

  private:
    std::vector<Diagnostic> diagnostics_;
};

// A simulation left its stability region: non-finite state or runaway energy.
class InstabilityError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

}  // namespace tomato
