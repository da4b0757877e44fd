#include "contact/contact_mesh.h"

#include <cmath>
#include <string>

#include "core/error.h"

namespace tomato::contact {

TriangleFeature featureAt(Real u, Real v, Real w, Real tolerance) {
    const Real c[3] = {u, v, w};
    int zeros = 0, zero = 0, other = 0;
    for (int k = 0; k < 3; ++k) {
        if (c[k] <= tolerance)
            ++zeros, zero = k;
        else
            other = k;
    }
    if (zeros >= 2) return {TriangleFeature::kVertex, other};
    if (zeros == 1) return {TriangleFeature::kEdge, zero};
    return {TriangleFeature::kFace, 0};
}

Vec3 triangleNormal(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 n = (b - a).cross(c - a);
    const Real len = n.norm();
    return len > 0 ? Vec3(n / len) : Vec3::Zero();
}

ContactMesh::ContactMesh(Vec3Array vertices, std::vector<Triangle> triangles)
    : vertices_(std::move(vertices)), triangles_(std::move(triangles)) {
    const Index n = static_cast<Index>(vertices_.size());
    first_.assign(n + 1, 0);
    for (std::size_t t = 0; t < triangles_.size(); ++t)
        for (Index i : triangles_[t]) {
            if (i < 0 || i >= n)
                throw InputError("contact mesh: triangle " + std::to_string(t) + " has vertex " +
                                 std::to_string(i) + ", but there are " + std::to_string(n) +
                                 " vertices");
            ++first_[i + 1];
        }
    for (Index i = 0; i < n; ++i) first_[i + 1] += first_[i];
    incident_.resize(first_[n]);
    std::vector<Index> fill(first_.begin(), first_.end() - 1);
    for (std::size_t t = 0; t < triangles_.size(); ++t)
        for (Index i : triangles_[t]) incident_[fill[i]++] = static_cast<Index>(t);
}

void ContactMesh::setVertices(const Vec3Array& vertices) {
    if (vertices.size() != vertices_.size())
        throw InputError("contact mesh: " + std::to_string(vertices.size()) +
                         " vertices given for a mesh of " + std::to_string(vertices_.size()));
    vertices_ = vertices;
}

Vec3 ContactMesh::faceNormal(Index t) const {
    const Triangle& tri = triangles_[t];
    return triangleNormal(vertices_[tri[0]], vertices_[tri[1]], vertices_[tri[2]]);
}

const Index* ContactMesh::trianglesAt(Index i, int* count) const {
    *count = first_[i + 1] - first_[i];
    return incident_.data() + first_[i];
}

Vec3 ContactMesh::contactNormal(Index t, Real u, Real v, Real w, Real tolerance) const {
    const Vec3 own = faceNormal(t);
    const TriangleFeature f = featureAt(u, v, w, tolerance);
    if (f.kind == TriangleFeature::kFace) return own;
    const Triangle& tri = triangles_[t];
    Vec3 sum = Vec3::Zero();
    int count = 0;
    if (f.kind == TriangleFeature::kEdge) {
        // The edge opposite corner f.index joins the other two corners.
        const Index i = tri[(f.index + 1) % 3], j = tri[(f.index + 2) % 3];
        const Index* around = trianglesAt(i, &count);
        for (int k = 0; k < count; ++k) {
            const Triangle& o = triangles_[around[k]];
            if (o[0] == j || o[1] == j || o[2] == j) sum += faceNormal(around[k]);
        }
    } else {
        const Index i = tri[f.index];
        const Index* around = trianglesAt(i, &count);
        for (int k = 0; k < count; ++k) {
            const Triangle& o = triangles_[around[k]];
            const int c = o[0] == i ? 0 : (o[1] == i ? 1 : 2);
            const Vec3 e1 = vertices_[o[(c + 1) % 3]] - vertices_[i];
            const Vec3 e2 = vertices_[o[(c + 2) % 3]] - vertices_[i];
            const Real angle = std::atan2(e1.cross(e2).norm(), e1.dot(e2));
            sum += angle * faceNormal(around[k]);
        }
    }
    const Real len = sum.norm();
    return len > 1e-12 ? Vec3(sum / len) : own;
}

}  // namespace tomato::contact
