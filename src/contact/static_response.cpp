#include "contact/static_response.h"

namespace tomato::contact {

ParticleMotion moveParticleAmongStaticTriangles(const ContactMesh& mesh,
                                                const std::vector<Index>& candidates, const Vec3& x,
                                                const Vec3& v, Real dt,
                                                const StaticResponseSettings& settings) {
    ParticleMotion out{x, v, 0, false};
    const Index n_all = static_cast<Index>(mesh.triangles().size());
    const Index n = candidates.empty() ? n_all : static_cast<Index>(candidates.size());
    const Vec3Array& vtx = mesh.vertices();
    Real remaining = dt;
    while (remaining > 0) {
        const Vec3 end = out.position + remaining * out.velocity;
        Real best_t = 2;
        Index best = -1;
        VertexFaceHit best_hit;
        for (Index k = 0; k < n; ++k) {
            const Index t = candidates.empty() ? k : candidates[k];
            const Triangle& tri = mesh.triangles()[t];
            const Vec3 &a = vtx[tri[0]], &b = vtx[tri[1]], &c = vtx[tri[2]];
            VertexFaceHit hit;
            if (vertexFaceCcd({out.position, a, b, c, end, a, b, c}, settings.ccd, &hit) &&
                hit.t < best_t)
                best_t = hit.t, best = t, best_hit = hit;
        }
        if (best < 0) {
            out.position = end;
            return out;
        }
        if (out.impacts == settings.max_impacts) {
            out.stopped = true;  // the position is the last safe one
            return out;
        }
        ++out.impacts;
        Vec3 normal = mesh.contactNormal(best, best_hit.u, best_hit.v, best_hit.w,
                                         settings.feature_tolerance);
        // The side the particle comes from is the one its velocity leaves (the surface
        // is still); moving along the surface, it keeps the side it is on.
        const Real along = out.velocity.dot(normal);
        const Vec3& corner = vtx[mesh.triangles()[best][0]];
        if (along > 0 || (along == 0 && (out.position - corner).dot(normal) < 0)) normal = -normal;
        const Vec3 impact = out.position + best_hit.t * (end - out.position);
        out.position = impact + settings.offset * normal;
        if (along != 0) out.velocity = reflect(out.velocity, normal);
        remaining *= 1 - best_hit.t;
    }
    return out;
}

}  // namespace tomato::contact
