#include "app/child_process.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>

namespace tomato::app {

int runProgram(const std::vector<std::string>& argv, std::string* captured) {
    if (argv.empty()) return 127;
    int fds[2] = {-1, -1};
    if (captured && pipe(fds) != 0) return 127;
    const pid_t pid = fork();
    if (pid < 0) return 127;
    if (pid == 0) {
        if (captured) {
            dup2(fds[1], STDOUT_FILENO);
            close(fds[0]), close(fds[1]);
        }
        std::vector<char*> args;
        for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
        args.push_back(nullptr);
        execvp(args[0], args.data());
        _exit(127);
    }
    if (captured) {
        close(fds[1]);
        char buf[4096];
        for (;;) {
            const ssize_t n = read(fds[0], buf, sizeof buf);
            if (n > 0)
                captured->append(buf, std::size_t(n));
            else if (n == 0 || errno != EINTR)
                break;
        }
        close(fds[0]);
    }
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) return 127;
    if (WIFEXITED(status)) return WEXITSTATUS(status);
    if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
    return 127;
}

std::string shellQuote(const std::string& word) {
    std::string out = "'";
    for (char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

}  // namespace tomato::app
