#include "io/rib_writer.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "io/atomic_file.h"
#include "io/obj_writer.h"

namespace tomato::io {

namespace {

using Triangles = std::vector<std::array<Index, 3>>;
using Mat4 = Eigen::Matrix<Real, 4, 4>;

constexpr Real kDegrees = std::numbers::pi_v<Real> / 180;

// Floats as the shortest text that reads back to the same float: the files stay small
// and identical from run to run (the golden test compares them byte for byte).
void put(std::ostream& out, Real v) {
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof buf, static_cast<float>(v));
    out.write(buf, r.ptr - buf);
}

void putVec(std::ostream& out, const Vec3& v) {
    put(out, v.x());
    out << ' ';
    put(out, v.y());
    out << ' ';
    put(out, v.z());
}

void requireFinite(const Vec3Array& x, const std::string& what) {
    for (const Vec3& p : x)
        if (!p.allFinite())
            throw std::runtime_error("RIB export: " + what + " has a position that is not finite");
}

// RenderMan's "fov" is the angle of the smaller image side; the scene's is vertical.
Real ribFov(const CameraDesc& c, int width, int height) {
    if (width >= height) return c.fov;
    const Real half = c.fov * kDegrees / 2;
    return 2 * std::atan(std::tan(half) * width / height) / kDegrees;
}

// The right-handed look-at view: world to a camera looking down -z, y up.
Mat4 rightHandedView(const CameraDesc& c) {
    const Vec3 f = (c.target - c.eye).normalized();
    const Vec3 r = f.cross(c.up).normalized();
    const Vec3 u = r.cross(f);
    Mat4 v = Mat4::Identity();
    v.block<1, 3>(0, 0) = r.transpose();
    v.block<1, 3>(1, 0) = u.transpose();
    v.block<1, 3>(2, 0) = -f.transpose();
    v(0, 3) = -r.dot(c.eye);
    v(1, 3) = -u.dot(c.eye);
    v(2, 3) = f.dot(c.eye);
    return v;
}

struct Material {
    Vec3 color;
    Real ks;  // plastic's specular weight
};

// Cloths warm, obstacles grey-brown, fluids blue; the n-th object of a kind takes the
// n-th colour of its palette, so that neighbouring objects stay apart.
Material clothMaterial(std::size_t i) {
    static const Vec3 palette[] = {
        {0.80, 0.22, 0.18}, {0.90, 0.70, 0.20}, {0.30, 0.60, 0.30}, {0.55, 0.30, 0.65}};
    return {palette[i % 4], 0.15};
}
Material obstacleMaterial(std::size_t i) {
    static const Vec3 palette[] = {{0.60, 0.60, 0.60}, {0.55, 0.45, 0.35}, {0.45, 0.50, 0.55}};
    return {palette[i % 3], 0.2};
}
Material fluidMaterial(std::size_t i) {
    static const Vec3 palette[] = {{0.20, 0.45, 0.90}, {0.15, 0.70, 0.75}};
    return {palette[i % 2], 0.5};
}

// `photon`: the photon pass's shading model of the object ("matte" receives caustics,
// "water" refracts them); none in the beauty pass.
void beginObject(std::ostream& out, const std::string& kind, const std::string& name,
                 const Material& m, const char* photon = nullptr) {
    out << "AttributeBegin\n";
    out << "  # " << kind << " \"" << name << "\"\n";
    if (photon) out << "  Attribute \"photon\" \"shadingmodel\" \"" << photon << "\"\n";
    out << "  Color [";
    putVec(out, m.color);
    out << "]\n  Surface \"plastic\" \"Ka\" [1] \"Kd\" [0.8] \"Ks\" [";
    put(out, m.ks);
    out << "] \"roughness\" [0.1]\n";
    // Cloths are seen from both sides and obstacles may be seen from inside.
    out << "  Sides 2\n";
}

// PointsPolygons of n-gons sharing one vertex list; `st` may be empty, holds one pair
// per vertex, or one per polygon corner (in the order of `indices`: "facevarying", for
// an imported mesh whose UV seams give one vertex two texture coordinates).
void pointsPolygons(std::ostream& out, int sides, const std::vector<Index>& indices,
                    const Vec3Array& x, const Vec3Array& n,
                    const std::vector<std::array<Real, 2>>& st, bool st_per_corner = false) {
    const std::size_t loops = indices.size() / sides;
    out << "  PointsPolygons [";
    for (std::size_t i = 0; i < loops; ++i) out << (i ? " " : "") << sides;
    out << "]\n    [";
    for (std::size_t i = 0; i < indices.size(); ++i) out << (i ? " " : "") << indices[i];
    out << "]\n    \"P\" [";
    for (std::size_t i = 0; i < x.size(); ++i) {
        if (i) out << ' ';
        putVec(out, x[i]);
    }
    out << "]\n    \"N\" [";
    for (std::size_t i = 0; i < n.size(); ++i) {
        if (i) out << ' ';
        putVec(out, n[i]);
    }
    out << "]";
    if (!st.empty()) {
        out << (st_per_corner ? "\n    \"facevarying float[2] st\" [" : "\n    \"st\" [");
        for (std::size_t i = 0; i < st.size(); ++i) {
            if (i) out << ' ';
            put(out, st[i][0]);
            out << ' ';
            put(out, st[i][1]);
        }
        out << "]";
    }
    out << "\n";
}

std::vector<Index> flatten(const Triangles& t) {
    std::vector<Index> v;
    v.reserve(3 * t.size());
    for (const auto& tri : t) v.insert(v.end(), tri.begin(), tri.end());
    return v;
}

// An imported mesh's UVs per triangle corner as RenderMan st: s = u, and t = 1 - v,
// since t = 0 is the top row of a RenderMan texture and v = 0 the bottom row of an OBJ's.
std::vector<std::array<Real, 2>> cornerSt(const std::vector<CornerUvs>& uvs) {
    std::vector<std::array<Real, 2>> st;
    st.reserve(3 * uvs.size());
    for (const CornerUvs& t : uvs)
        for (const auto& uv : t) st.push_back({uv[0], 1 - uv[1]});
    return st;
}

// Planar texture coordinates over the two longest sides of the bounds of `x`, for
// meshes that carry no UVs of their own.
std::vector<std::array<Real, 2>> planarSt(const Vec3Array& x) {
    AABB b;
    for (const Vec3& p : x) b.expand(p);
    const Vec3 size = b.size();
    int a0 = 0, a1 = 1, a2 = 2;  // sorted by extent, largest first
    if (size[a1] > size[a0]) std::swap(a0, a1);
    if (size[a2] > size[a1]) std::swap(a1, a2);
    if (size[a1] > size[a0]) std::swap(a0, a1);
    std::vector<std::array<Real, 2>> st(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
        const Real s = size[a0] > 0 ? (x[i][a0] - b.min[a0]) / size[a0] : 0;
        const Real t = size[a1] > 0 ? (x[i][a1] - b.min[a1]) / size[a1] : 0;
        st[i] = {s, t};
    }
    return st;
}

void writeCloth(std::ostream& out, const ClothObject& c, std::size_t i, const char* photon) {
    const cloth::Cloth& cl = c.cloth();
    const Vec3Array& x = cl.positions();
    requireFinite(x, "cloth \"" + c.name() + "\"");
    std::vector<std::array<Real, 2>> st;
    const cloth::ClothMesh& mesh = cl.mesh();
    if (mesh.isGrid()) {
        // Vertex i + nx*j of the grid (cloth/cloth_mesh.h) gets (i/(nx-1), j/(ny-1)).
        st.resize(x.size());
        for (int j = 0; j < mesh.grid_ny; ++j)
            for (int k = 0; k < mesh.grid_nx; ++k)
                st[k + mesh.grid_nx * j] = {Real(k) / (mesh.grid_nx - 1),
                                            Real(j) / (mesh.grid_ny - 1)};
    } else if (!mesh.hasUvs()) {
        st = planarSt(mesh.rest);
    } else {
        st = cornerSt(mesh.corner_uvs);
    }
    beginObject(out, "cloth", c.name(), clothMaterial(i), photon);
    pointsPolygons(out, 3, flatten(cl.triangles()), x, vertexNormals(x, cl.triangles()), st,
                   mesh.hasUvs());
    out << "AttributeEnd\n";
}

// A box as six quads with their own vertices, so each face is flat-shaded. A box that
// keeps things inside it (a tank) shows its inner faces and leaves out the walls between
// it and the camera, so that what it holds stays visible.
void writeBox(std::ostream& out, const Obstacle& o, const Vec3& eye) {
    std::vector<Index> idx;
    Vec3Array x, n;
    std::vector<std::array<Real, 2>> st;
    for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side) {
            Vec3 normal = Vec3::Zero();
            normal[axis] = side ? 1 : -1;
            const int a = (axis + 1) % 3, b = (axis + 2) % 3;
            Vec3 c = o.min;
            c[axis] = side ? o.max[axis] : o.min[axis];
            const bool camera_outside = (eye[axis] - c[axis]) * normal[axis] > 0;
            if (o.inside) {
                if (camera_outside) continue;
                normal = -normal;
            }
            const Index first = static_cast<Index>(x.size());
            const Real ua[4] = {0, 1, 1, 0}, ub[4] = {0, 0, 1, 1};
            for (int k = 0; k < 4; ++k) {
                Vec3 p = c;
                p[a] = ua[k] ? o.max[a] : o.min[a];
                p[b] = ub[k] ? o.max[b] : o.min[b];
                x.push_back(p);
                n.push_back(normal);
                st.push_back({ua[k], ub[k]});
                idx.push_back(first + k);
            }
        }
    if (!x.empty()) pointsPolygons(out, 4, idx, x, n, st);
}

// A plane as a square centred on the point of the plane nearest the scene, wide enough
// (a hundred times the scene) to reach the horizon in any view of the scene.
void writePlane(std::ostream& out, const Obstacle& o, const AABB& bounds) {
    const Vec3 nrm = o.normal.normalized();
    const Vec3 centre = bounds.empty() ? o.point : bounds.center();
    const Vec3 c = centre - nrm.dot(centre - o.point) * nrm;
    const Real extent = bounds.empty() ? 1 : std::max<Real>(bounds.size().norm(), 0.1);
    const Real half = 100 * extent;
    const Vec3 helper = std::abs(nrm.x()) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
    const Vec3 e1 = nrm.cross(helper).normalized(), e2 = nrm.cross(e1);
    const Vec3Array x = {c - half * e1 - half * e2, c + half * e1 - half * e2,
                         c + half * e1 + half * e2, c - half * e1 + half * e2};
    pointsPolygons(out, 4, {0, 1, 2, 3}, x, Vec3Array(4, nrm), {{0, 0}, {1, 0}, {1, 1}, {0, 1}});
}

void writeObstacle(std::ostream& out, const Obstacle& o, std::size_t i, const Vec3& eye,
                   const AABB& bounds, const char* photon) {
    requireFinite(o.vertices, "obstacle \"" + o.name + "\"");
    beginObject(out, "obstacle", o.name, obstacleMaterial(i), photon);
    switch (o.shape) {
        case ObstacleShape::Box:
            writeBox(out, o, eye);
            break;
        case ObstacleShape::Plane:
            writePlane(out, o, bounds);
            break;
        case ObstacleShape::Sphere: {
            Vec3Array n(o.vertices.size());
            for (std::size_t k = 0; k < n.size(); ++k)
                n[k] = (o.vertices[k] - o.center).normalized();
            pointsPolygons(out, 3, flatten(o.triangles), o.vertices, n, planarSt(o.vertices));
            break;
        }
        case ObstacleShape::Mesh:
            pointsPolygons(out, 3, flatten(o.triangles), o.vertices,
                           vertexNormals(o.vertices, o.triangles),
                           o.hasUvs() ? cornerSt(o.corner_uvs) : planarSt(o.vertices), o.hasUvs());
            break;
    }
    out << "AttributeEnd\n";
}

Real fluidSpacing(const SceneDesc& scene, const std::string& name) {
    for (const FluidDesc& f : scene.fluids)
        if (f.name == name && !f.emitters.empty()) return f.emitters.front().settings.spacing;
    return 0.01;
}

void writeFluid(std::ostream& out, const World::FluidObject& f, std::size_t i,
                const SceneDesc& scene, bool spheres) {
    const Vec3Array& x = f.fluid->positions();
    requireFinite(x, "fluid \"" + f.name + "\"");
    if (x.empty()) return;  // nothing emitted yet: Points needs at least one point
    const Real spacing = fluidSpacing(scene, f.name);
    if (spheres) {
        // Photons pass through points untouched (Pixie traces no Points): in the photon
        // pass each particle is a water sphere of one spacing across.
        beginObject(out, "fluid", f.name, fluidMaterial(i), "water");
        for (const Vec3& p : x) {
            out << "  TransformBegin Translate ";
            putVec(out, p);
            out << " Sphere ";
            put(out, spacing / 2);
            out << ' ';
            put(out, -spacing / 2);
            out << ' ';
            put(out, spacing / 2);
            out << " 360 TransformEnd\n";
        }
        out << "AttributeEnd\n";
        return;
    }
    beginObject(out, "fluid", f.name, fluidMaterial(i));
    out << "  Points \"P\" [";
    for (std::size_t k = 0; k < x.size(); ++k) {
        if (k) out << ' ';
        putVec(out, x[k]);
    }
    out << "]\n    \"constantwidth\" [";
    put(out, spacing);
    out << "]\nAttributeEnd\n";
}

std::vector<LightDesc> sceneLights(const SceneDesc& scene, const CameraDesc& cam,
                                   const AABB& bounds) {
    std::vector<LightDesc> lights = scene.lights;
    const Vec3 centre = bounds.empty() ? cam.target : bounds.center();
    if (lights.empty()) {
        // No light in the scene: a key light above, to the right of and in front of the
        // scene, at the camera's distance, so that horizontal and vertical faces are lit.
        LightDesc key;
        key.position = centre + (cam.eye - centre).norm() * Vec3(1, 2, 1.5).normalized();
        lights.push_back(key);
    }
    return lights;
}

void writeLights(std::ostream& out, const std::vector<LightDesc>& lights, const Vec3& centre,
                 int handle) {
    for (const LightDesc& l : lights) {
        // A pointlight falls off with the squared distance; scaled so that `intensity`
        // is the light that reaches the centre of the scene.
        const Real d2 = std::max<Real>((l.position - centre).squaredNorm(), 1e-6);
        out << "    LightSource \"pointlight\" " << handle++ << " \"from\" [";
        putVec(out, l.position);
        out << "] \"intensity\" [";
        put(out, l.intensity * d2);
        out << "] \"lightcolor\" [";
        putVec(out, l.color);
        out << "]\n";
    }
}

void writeObjects(std::ostream& out, const World& world, const Vec3& eye, const AABB& bounds,
                  bool photon_pass) {
    const char* receiver = photon_pass ? "matte" : nullptr;
    for (std::size_t i = 0; i < world.cloths().size(); ++i)
        writeCloth(out, world.cloths()[i], i, receiver);
    for (std::size_t i = 0; i < world.obstacles().size(); ++i)
        writeObstacle(out, world.obstacles()[i], i, eye, bounds, receiver);
    // With output { surface } the liquid is its extracted surface (thesis ch. 7), as in the
    // OpenGL frames: one mesh for every fluid, with the field's normals, and no particles.
    if (const surface::SurfaceMesh* sm = world.surfaceMesh()) {
        if (sm->triangles.empty()) return;
        requireFinite(sm->positions, "the fluid surface");
        beginObject(out, "fluid", "surface", fluidMaterial(0), photon_pass ? "water" : nullptr);
        pointsPolygons(out, 3, flatten(sm->triangles), sm->positions, sm->normals, {});
        out << "AttributeEnd\n";
        return;
    }
    for (std::size_t i = 0; i < world.fluids().size(); ++i)
        writeFluid(out, world.fluids()[i], i, world.scene(), photon_pass);
}

}  // namespace

const char* causticlightShader() {
    return R"(/* The caustics of a RIB written with caustics on (Tomato, io/rib_writer.h): the
   light the photon pass stored in the caustic map, looked up where the beauty pass shades. */
light causticlight(string map = ""; float estimator = 50; output float __nonspecular = 1;)
{
    normal Ns = faceforward(normalize(N), I);
    illuminate(P + Ns) {
        Cl = photonmap(map, Ps, Ns, "estimator", estimator);
    }
}
)";
}

AABB sceneBounds(const World& world) {
    AABB b;
    AABB obstacles;
    for (const Obstacle& o : world.obstacles())
        for (const Vec3& v : o.vertices) obstacles.expand(v);
    b.expand(obstacles);
    const Vec3 g = world.scene().gravity;
    const Real gn = g.norm();
    for (const ClothObject& c : world.cloths()) {
        AABB cb;
        for (const Vec3& p : c.cloth().positions()) cb.expand(p);
        b.expand(cb);
        if (cb.empty() || gn == 0) continue;
        // Room for the cloth to hang down by its largest extent, but not below the
        // lowest obstacle (it drapes over it).
        const Vec3 down = g / gn;
        const Real reach = cb.size().maxCoeff();
        Real deepest = std::numeric_limits<Real>::infinity();
        if (!obstacles.empty()) {
            deepest = -deepest;
            for (int k = 0; k < 8; ++k) {
                const Vec3 corner((k & 1) ? obstacles.max.x() : obstacles.min.x(),
                                  (k & 2) ? obstacles.max.y() : obstacles.min.y(),
                                  (k & 4) ? obstacles.max.z() : obstacles.min.z());
                deepest = std::max(deepest, corner.dot(down));
            }
        }
        for (int k = 0; k < 8; ++k) {
            const Vec3 corner((k & 1) ? cb.max.x() : cb.min.x(), (k & 2) ? cb.max.y() : cb.min.y(),
                              (k & 4) ? cb.max.z() : cb.min.z());
            const Real room = std::clamp(deepest - corner.dot(down), Real(0), reach);
            b.expand(corner + room * down);
        }
    }
    for (const World::FluidObject& f : world.fluids())
        for (const Vec3& p : f.fluid->positions()) b.expand(p);
    return b;
}

CameraDesc ribCamera(const SceneDesc& scene, const AABB& bounds, int width, int height) {
    if (scene.camera) return *scene.camera;
    CameraDesc c;
    if (bounds.empty()) return c;
    // From the front (+z), a little to the right and 25 degrees up: horizontal cloths
    // are seen as surfaces rather than edges, and boxes show three faces.
    const Real elevation = 25 * kDegrees, azimuth = 20 * kDegrees;
    const Vec3 dir(std::sin(azimuth) * std::cos(elevation), std::sin(elevation),
                   std::cos(azimuth) * std::cos(elevation));
    const Real radius = std::max<Real>(Real(0.5) * bounds.size().norm(), 0.05);
    const Real half_v = c.fov * kDegrees / 2;
    const Real half_h = std::atan(std::tan(half_v) * width / height);
    // The enclosing sphere fits the narrower of the two half-angles, with 5% to spare.
    const Real distance = 1.05 * radius / std::sin(std::min(half_v, half_h));
    c.target = bounds.center();
    c.eye = c.target + distance * dir;
    return c;
}

Mat4 ribWorldToCamera(const CameraDesc& camera) {
    Mat4 flip = Mat4::Identity();
    flip(2, 2) = -1;
    return flip * rightHandedView(camera);
}

Vec3 ribProject(const CameraDesc& camera, int width, int height, const Vec3& p) {
    const Eigen::Matrix<Real, 4, 1> q =
        ribWorldToCamera(camera) * Eigen::Matrix<Real, 4, 1>(p.x(), p.y(), p.z(), 1);
    const Real t = std::tan(ribFov(camera, width, height) * kDegrees / 2);
    const Real xs = q.x() / (q.z() * t), ys = q.y() / (q.z() * t);
    // The screen window spans [-1, 1] along the smaller image side.
    const Real aspect = Real(width) / height;
    const Real sx = aspect >= 1 ? aspect : 1, sy = aspect >= 1 ? 1 : 1 / aspect;
    return Vec3((xs / sx + 1) / 2 * width, (1 - ys / sy) / 2 * height, q.z());
}

void writeRib(std::ostream& out, const World& world, int frame, const RibSettings& s) {
    const SceneDesc& scene = world.scene();
    const CameraDesc& cam = s.camera;
    if (!cam.eye.allFinite() || !cam.target.allFinite() || !cam.up.allFinite())
        throw std::runtime_error("RIB export: the camera is not finite");
    const AABB bounds = sceneBounds(world);

    out << "##RenderMan RIB\n";
    if (!s.title.empty()) out << "# " << s.title << "\n";
    out << "version 3.04\n";
    const std::vector<LightDesc> lights = sceneLights(scene, cam, bounds);
    const Vec3 centre = bounds.empty() ? cam.target : bounds.center();
    if (s.caustics) {
        // The thesis' first pass: photons from the lights, refracted by the water, stored
        // where they land in the caustic map the beauty pass reads.
        out << "FrameBegin " << frame << "\n";
        out << "  Hider \"photon\" \"emit\" [" << s.photons << "]\n";
        out << "  WorldBegin\n";
        writeLights(out, lights, centre, 1);
        out << "    Attribute \"photon\" \"causticmap\" \"" << s.caustic_map << "\"\n";
        out << "    Attribute \"trace\" \"maxspeculardepth\" [5]\n";
        writeObjects(out, world, cam.eye, bounds, true);
        out << "  WorldEnd\n";
        out << "FrameEnd\n";
    }
    out << "FrameBegin " << frame << "\n";
    out << "  Display \"" << s.image << "\" \"file\" \"rgba\"\n";
    out << "  Format " << s.width << ' ' << s.height << " 1\n";
    out << "  PixelSamples " << s.pixel_samples << ' ' << s.pixel_samples << "\n";
    out << "  ShadingRate 1\n";
    out << "  Projection \"perspective\" \"fov\" [";
    put(out, ribFov(cam, s.width, s.height));
    out << "]\n";
    // Near and far planes around the scene, the ground planes' far edges included.
    const Real extent = bounds.empty() ? 1 : std::max<Real>(bounds.size().norm(), 0.1);
    const Real reach =
        (cam.eye - (bounds.empty() ? cam.target : bounds.center())).norm() + 200 * extent;
    out << "  Clipping ";
    put(out, std::max<Real>(1e-3 * extent, 1e-4));
    out << ' ';
    put(out, reach);
    out << "\n";
    // RenderMan's camera space is left-handed (x right, y up, z into the screen): the
    // right-handed look-at view looks down -z, and the flip of z turns one into the other
    // without mirroring the image.
    out << "  Scale 1 1 -1\n";
    const Mat4 v = rightHandedView(cam);
    out << "  ConcatTransform [";
    // RIB matrices act on row vectors: the transpose of `v`, listed row by row.
    for (int col = 0; col < 4; ++col)
        for (int row = 0; row < 4; ++row) {
            if (col || row) out << ' ';
            put(out, v(row, col));
        }
    out << "]\n";
    out << "  WorldBegin\n";
    out << "    LightSource \"ambientlight\" 1 \"intensity\" [0.15]\n";
    writeLights(out, lights, centre, 2);
    if (s.caustics) {
        // The second pass: the caustics as a light (causticlightShader()) that looks the
        // first pass's photons up.
        out << "    LightSource \"causticlight\" " << lights.size() + 2 << " \"map\" \""
            << s.caustic_map << "\"\n";
    }
    writeObjects(out, world, cam.eye, bounds, false);
    out << "  WorldEnd\n";
    out << "FrameEnd\n";
}

void writeRibFile(const std::string& path, const World& world, int frame,
                  const RibSettings& settings) {
    writeFileAtomically(path, [&](std::ostream& out) { writeRib(out, world, frame, settings); });
}

}  // namespace tomato::io
