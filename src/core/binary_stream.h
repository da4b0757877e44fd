#pragma once
// Bit-exact binary encoding of run-time state for checkpoints (scene/checkpoint.h):
// doubles and integers as their bytes (little-endian hosts only; the checkpoint header
// records the byte order so that a foreign file is refused, not misread), vectors with
// their length first. A reader past the end, or a length that does not fit what is left,
// throws CorruptData rather than reading garbage or allocating without bound.
#include <cstdint>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "core/types.h"

namespace tomato {

// A checkpoint (or any binary state) that is truncated or inconsistent.
class CorruptData : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

// A CorruptData whose message is the parts streamed one after the other (numbers as
// numbers), without chains of std::string concatenation.
template <class... Parts>
CorruptData corruptData(const Parts&... parts) {
    std::ostringstream s;
    (s << ... << parts);
    return CorruptData(s.str());
}

class BinaryWriter {
  public:
    template <class T>
    void pod(const T& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        bytes_.append(reinterpret_cast<const char*>(&v), sizeof(T));
    }
    void real(Real v) { pod(v); }
    void i64(std::int64_t v) { pod(v); }
    void u64(std::uint64_t v) { pod(v); }
    void boolean(bool v) { pod(std::uint8_t(v ? 1 : 0)); }
    void string(const std::string& s) {
        u64(s.size());
        bytes_.append(s);
    }
    template <class T>
    void vector(const std::vector<T>& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        u64(v.size());
        if (!v.empty())
            bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
    }
    void vec3s(const Vec3Array& v) {
        u64(v.size());
        for (const Vec3& x : v) real(x.x()), real(x.y()), real(x.z());
    }
    void vec3(const Vec3& x) { real(x.x()), real(x.y()), real(x.z()); }
    const std::string& bytes() const { return bytes_; }

  private:
    std::string bytes_;
};

class BinaryReader {
  public:
    explicit BinaryReader(std::string_view bytes) : data_(bytes) {}
    template <class T>
    T pod() {
        static_assert(std::is_trivially_copyable_v<T>);
        need(sizeof(T));
        T v;
        std::memcpy(&v, data_.data() + pos_, sizeof(T));
        pos_ += sizeof(T);
        return v;
    }
    Real real() { return pod<Real>(); }
    std::int64_t i64() { return pod<std::int64_t>(); }
    std::uint64_t u64() { return pod<std::uint64_t>(); }
    bool boolean() {
        const auto b = pod<std::uint8_t>();
        if (b > 1) throw corruptData("a boolean field holds ", int(b));
        return b == 1;
    }
    std::string string() {
        const std::uint64_t n = count(1);
        std::string s(std::size_t(n), '\0');
        if (n) std::memcpy(s.data(), data_.data() + pos_, std::size_t(n));
        pos_ += n;
        return s;
    }
    template <class T>
    std::vector<T> vector() {
        const std::uint64_t n = count(sizeof(T));
        std::vector<T> v(n);
        if (n) std::memcpy(v.data(), data_.data() + pos_, n * sizeof(T));
        pos_ += n * sizeof(T);
        return v;
    }
    Vec3Array vec3s() {
        const std::uint64_t n = count(3 * sizeof(Real));
        Vec3Array v(n);
        for (Vec3& x : v) x = vec3();
        return v;
    }
    Vec3 vec3() {
        const Real a = real(), b = real(), c = real();
        return Vec3(a, b, c);
    }
    bool atEnd() const { return pos_ == data_.size(); }
    std::size_t position() const { return pos_; }

  private:
    void need(std::size_t n) const {
        if (data_.size() - pos_ < n) throw corruptData("the data ends early");
    }
    // A length prefix, checked against what is left before anything is allocated.
    std::uint64_t count(std::size_t element) {
        const std::uint64_t n = u64();
        if (element && n > (data_.size() - pos_) / element)
            throw corruptData("a length field (", n, ") runs past the end");
        return n;
    }
    std::string_view data_;
    std::size_t pos_ = 0;
};

// FNV-1a, 64 bits: the checkpoint's checksum and scene hash (cheap, no dependency; it
// detects damage, it is not a defence against a forger).
inline std::uint64_t fnv1a64(std::string_view bytes) {
    std::uint64_t h = 1469598103934665603ull;
    for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
    return h;
}

}  // namespace tomato
