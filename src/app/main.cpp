// The `tomato` command-line tool; see `tomato --help` and README.md.
#include <exception>
#include <iostream>

#include "app/commands.h"

int main(int argc, char** argv) {
    try {
        return tomato::app::runCommandLine(argc, argv);
    } catch (const std::exception& e) {
        std::cerr << "tomato: internal error: " << e.what() << '\n';
        return tomato::app::kFailure;
    }
}
