#include "io/obj_writer.h"

#include <charconv>
#include <stdexcept>

#include "io/atomic_file.h"

namespace tomato::io {

Vec3Array vertexNormals(const Vec3Array& x, const std::vector<std::array<Index, 3>>& triangles) {
    Vec3Array n(x.size(), Vec3::Zero());
    for (const auto& t : triangles) {
        // The cross product's length is twice the area, hence the area weighting.
        const Vec3 c = (x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]);
        for (Index i : t) n[i] += c;
    }
    for (Vec3& v : n) {
        const Real len = v.norm();
        v = len > 0 ? Vec3(v / len) : Vec3(0, 1, 0);
    }
    return n;
}

namespace {
void put(std::ostream& out, Real v) {
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof buf, static_cast<float>(v));
    out.write(buf, r.ptr - buf);
}
}  // namespace

namespace {
void writeObjWith(const std::string& path, const Vec3Array& x, const Vec3Array& normals,
                  const std::vector<std::array<Index, 3>>& triangles,
                  const std::string& object_name) {
    const bool with_normals = !normals.empty();
    for (std::size_t i = 0; i < x.size(); ++i)
        if (!x[i].allFinite())
            throw std::runtime_error("refusing to write " + path + ": vertex " + std::to_string(i) +
                                     " is not finite");
    writeFileAtomically(path, [&](std::ostream& out) {
        out << "# Tomato\n";
        if (!object_name.empty()) out << "o " << object_name << '\n';
        for (const Vec3& p : x) {
            out << "v ";
            put(out, p.x());
            out << ' ';
            put(out, p.y());
            out << ' ';
            put(out, p.z());
            out << '\n';
        }
        for (const Vec3& n : normals) {
            out << "vn ";
            put(out, n.x());
            out << ' ';
            put(out, n.y());
            out << ' ';
            put(out, n.z());
            out << '\n';
        }
        for (const auto& t : triangles) {
            out << 'f';
            for (Index i : t) {
                out << ' ' << (i + 1);
                if (with_normals) out << "//" << (i + 1);
            }
            out << '\n';
        }
    });
}

}  // namespace

void writeObj(const std::string& path, const Vec3Array& x,
              const std::vector<std::array<Index, 3>>& triangles, bool with_normals,
              const std::string& object_name) {
    writeObjWith(path, x, with_normals ? vertexNormals(x, triangles) : Vec3Array{}, triangles,
                 object_name);
}

void writeObj(const std::string& path, const Vec3Array& x, const Vec3Array& normals,
              const std::vector<std::array<Index, 3>>& triangles, const std::string& object_name) {
    if (normals.size() != x.size())
        throw std::runtime_error("refusing to write " + path + ": " +
                                 std::to_string(normals.size()) + " normals for " +
                                 std::to_string(x.size()) + " vertices");
    for (std::size_t i = 0; i < normals.size(); ++i)
        if (!normals[i].allFinite())
            throw std::runtime_error("refusing to write " + path + ": normal " + std::to_string(i) +
                                     " is not finite");
    writeObjWith(path, x, normals, triangles, object_name);
}

}  // namespace tomato::io
