#pragma once
// A triangle mesh as contact sees it: vertices, triangles and which triangles meet at
// each vertex, so that a contact on a shared edge or vertex uses the normals of every
// triangle there (thesis sec. 6.2.3, fig. 6.3: taking one triangle's normal lets
// particles through between two triangles).
#include <array>
#include <vector>

#include "core/types.h"

namespace tomato::contact {

using Triangle = std::array<Index, 3>;

// Where on a triangle a contact lies, from its barycentric coordinates.
struct TriangleFeature {
    enum Kind { kFace, kEdge, kVertex } kind = kFace;
    // kVertex: the corner (0, 1, 2 for a, b, c); kEdge: the corner opposite the edge
    // (edge 0 is b-c, 1 is c-a, 2 is a-b); kFace: unused.
    int index = 0;
};

// The feature a point u a + v b + w c lies on: a vertex when two coordinates are within
// `tolerance` of 0, an edge when one is, else the face.
TriangleFeature featureAt(Real u, Real v, Real w, Real tolerance);

// The unit normal of triangle (a, b, c) by its winding ((b - a) x (c - a)); zero when
// degenerate.
Vec3 triangleNormal(const Vec3& a, const Vec3& b, const Vec3& c);

class ContactMesh {
  public:
    ContactMesh() = default;
    // Throws InputError on a triangle index out of range.
    ContactMesh(Vec3Array vertices, std::vector<Triangle> triangles);

    const Vec3Array& vertices() const { return vertices_; }
    const std::vector<Triangle>& triangles() const { return triangles_; }
    // Moves the vertices (same count); the adjacency stays.
    void setVertices(const Vec3Array& vertices);

    Vec3 faceNormal(Index t) const;
    // The triangles that have vertex i.
    const Index* trianglesAt(Index i, int* count) const;

    // The unit contact normal at the point (u, v, w) of triangle t (fig. 6.3), oriented as
    // the triangles' winding: the face normal inside the face; on an edge, the mean of the
    // normals of the triangles sharing it; at a vertex, the mean of the normals of all
    // triangles around it weighted by their angle there (a corner of a box gets the
    // diagonal whatever the faces' triangulation). Falls back to the face normal when the
    // mean vanishes (a sheet folded flat onto itself).
    Vec3 contactNormal(Index t, Real u, Real v, Real w, Real tolerance) const;

  private:
    Vec3Array vertices_;
    std::vector<Triangle> triangles_;
    std::vector<Index> first_;  // triangles at vertex i: incident_[first_[i] .. first_[i+1])
    std::vector<Index> incident_;
};

}  // namespace tomato::contact
