#include "spatial/prime.h"

namespace tomato::spatial {

static bool isPrime(std::uint64_t n) {
    if (n < 2) return false;
    if (n % 2 == 0) return n == 2;
    for (std::uint64_t d = 3; d * d <= n; d += 2)
        if (n % d == 0) return false;
    return true;
}

std::uint64_t nextPrime(std::uint64_t n) {
    if (n <= 2) return 2;
    while (!isPrime(n)) ++n;
    return n;
}

}  // namespace tomato::spatial
