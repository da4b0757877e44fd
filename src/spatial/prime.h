#pragma once
// Table sizes of the spatial hashes: a prime >= the element count spreads eq. 5.2's
// keys best (thesis sec. 5.3.1, after Teschner et al. 2003).
#include <cstdint>

namespace tomato::spatial {

// The smallest prime >= n (n >= 2 gives at least 2).
std::uint64_t nextPrime(std::uint64_t n);

}  // namespace tomato::spatial
