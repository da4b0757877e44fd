#pragma once
// Table sizes of the spatial hashes: a prime >= the element count spreads eq. 5.2's
// keys best (thesis sec. 5.3.1, after Teschner et al. 2003). The "mod m" of eqs. 5.2 and
// 5.3 is the hot operation of every hash query, and a 64-bit division costs tens of
// cycles: PrimeModulus keeps the prime and reduces by a precomputed reciprocal instead
// (Barrett reduction: one high multiply, one multiply, one conditional subtraction).
#include <cstdint>

namespace tomato::spatial {

// The smallest prime >= n (n >= 2 gives at least 2).
std::uint64_t nextPrime(std::uint64_t n);

// a mod m for any 64-bit a, exactly, without a division instruction.
class PrimeModulus {
  public:
    PrimeModulus() = default;
    // m >= 2 (a table size from nextPrime()).
    explicit PrimeModulus(std::uint64_t m)
        : m_(m), reciprocal_(~std::uint64_t(0) / (m > 1 ? m : 2)) {}
    std::uint64_t value() const { return m_; }
    // q = floor(a * floor((2^64 - 1) / m) / 2^64) undershoots a / m by less than 2, so
    // the remainder a - q m is in [0, 2m) and one subtraction finishes it.
    std::uint64_t reduce(std::uint64_t a) const {
        const std::uint64_t q = std::uint64_t((unsigned __int128)a * reciprocal_ >> 64);
        std::uint64_t r = a - q * m_;
        if (r >= m_) r -= m_;
        if (r >= m_) r -= m_;
        return r;
    }
    // (a + b) mod m for a, b < m: the running sum of eq. 5.3.
    std::uint64_t add(std::uint64_t a, std::uint64_t b) const {
        const std::uint64_t s = a + b;
        return s >= m_ ? s - m_ : s;
    }

  private:
    std::uint64_t m_ = 0, reciprocal_ = 0;
};

}  // namespace tomato::spatial
