#include "contact/surface_map.h"

#include <png.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace tomato::contact {

SurfaceMap::SurfaceMap(int width, int height, std::vector<std::uint8_t> rgb, Real height_scale)
    : width_(width), height_(height), height_scale_(height_scale), rgb_(std::move(rgb)) {
    if (width <= 0 || height <= 0 || rgb_.size() != std::size_t(width) * std::size_t(height) * 3)
        throw InputError("a surface map needs width x height x 3 bytes, got " +
                         std::to_string(rgb_.size()) + " for " + std::to_string(width) + " x " +
                         std::to_string(height));
    if (!(height_scale >= 0) || !std::isfinite(height_scale))
        throw InputError("a surface map's height must be >= 0 m, got " +
                         std::to_string(height_scale));
    // The normal map (sec. 6.4.1, fig. 6.7 d), precomputed once: the height's gradient per
    // unit of s and t by central differences between texel centres (one-sided at the
    // border), exact for a height that varies linearly.
    const std::size_t n = std::size_t(width_) * std::size_t(height_);
    dh_ds_.assign(n, 0);
    dh_dt_.assign(n, 0);
    const Real to_m = height_scale_ / 255;
    const auto h = [&](int x, int y) { return to_m * Real(channel(x, y, 0)); };
    for (int y = 0; y < height_; ++y)
        for (int x = 0; x < width_; ++x) {
            const std::size_t k = std::size_t(y) * std::size_t(width_) + std::size_t(x);
            const int x0 = std::max(0, x - 1), x1 = std::min(width_ - 1, x + 1);
            const int y0 = std::max(0, y - 1), y1 = std::min(height_ - 1, y + 1);
            // A texel spans 1 / width of s: (h1 - h0) / ((x1 - x0) / width).
            if (x1 > x0) dh_ds_[k] = (h(x1, y) - h(x0, y)) * Real(width_) / Real(x1 - x0);
            if (y1 > y0) dh_dt_[k] = (h(x, y1) - h(x, y0)) * Real(height_) / Real(y1 - y0);
        }
}

SurfaceMap SurfaceMap::load(const std::string& path, Real height_scale) {
    png_image img{};
    img.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&img, path.c_str()))
        throw InputError("map '" + path + "' is not a PNG libpng can read (" + img.message +
                         "); give an RGB PNG (red: height, green: normal friction, 0 = hole, "
                         "blue: tangential friction)");
    // Read as RGBA so that an image with alpha is not composited: alpha is ignored.
    img.format = PNG_FORMAT_RGBA;
    std::vector<std::uint8_t> rgba(PNG_IMAGE_SIZE(img));
    if (!png_image_finish_read(&img, nullptr, rgba.data(), 0, nullptr)) {
        const std::string why = img.message;
        png_image_free(&img);
        throw InputError("map '" + path + "' could not be decoded (" + why + ")");
    }
    const std::size_t n = std::size_t(img.width) * std::size_t(img.height);
    std::vector<std::uint8_t> rgb(n * 3);
    for (std::size_t i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) rgb[3 * i + std::size_t(c)] = rgba[4 * i + std::size_t(c)];
    try {
        return SurfaceMap(int(img.width), int(img.height), std::move(rgb), height_scale);
    } catch (const InputError& e) {
        throw InputError("map '" + path + "': " + e.what());
    }
}

namespace {

// Bilinear weights between texel centres along one axis of n texels, clamped.
struct Lerp {
    int i0, i1;
    Real f;
};

Lerp lerpAt(Real s, int n) {
    const Real x = std::clamp(s * Real(n) - 0.5, Real(0), Real(n - 1));
    const int i0 = std::min(int(x), n - 1);
    return {i0, std::min(i0 + 1, n - 1), x - Real(i0)};
}

int nearestTexel(Real s, int n) {
    if (!(s > 0)) return 0;  // also NaN
    return std::min(int(s * Real(n)), n - 1);
}

}  // namespace

MapSample SurfaceMap::sample(const TexCoord& st) const {
    MapSample out;
    if (empty()) return out;
    const Lerp lx = lerpAt(st[0], width_), ly = lerpAt(st[1], height_);
    // As nested a + f (b - a): four equal texels give their value exactly, so a uniform
    // map (0, 255, 255) scales by exactly 1.
    const auto mix = [&](auto&& at) {
        const Real v00 = at(lx.i0, ly.i0), v10 = at(lx.i1, ly.i0);
        const Real v01 = at(lx.i0, ly.i1), v11 = at(lx.i1, ly.i1);
        const Real top = v00 + lx.f * (v10 - v00), bottom = v01 + lx.f * (v11 - v01);
        return top + ly.f * (bottom - top);
    };
    const auto byte = [&](int c) {
        return mix([&](int x, int y) { return Real(channel(x, y, c)); }) / 255;
    };
    const auto texel = [&](const std::vector<Real>& v) {
        return mix(
            [&](int x, int y) { return v[std::size_t(y) * std::size_t(width_) + std::size_t(x)]; });
    };
    out.hole = isHole(st);
    out.height = height_scale_ * byte(0);
    out.normal_scale = byte(1);
    out.tangential_scale = byte(2);
    out.dh_ds = texel(dh_ds_);
    out.dh_dt = texel(dh_dt_);
    return out;
}

bool SurfaceMap::isHole(const TexCoord& st) const {
    if (empty()) return false;
    return channel(nearestTexel(st[0], width_), nearestTexel(st[1], height_), 1) == 0;
}

bool SurfaceMap::isHoleNear(const TexCoord& st, Real tolerance) const {
    if (empty()) return false;
    const int x0 = nearestTexel(st[0] - tolerance, width_),
              x1 = nearestTexel(st[0] + tolerance, width_);
    const int y0 = nearestTexel(st[1] - tolerance, height_),
              y1 = nearestTexel(st[1] + tolerance, height_);
    for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x)
            if (channel(x, y, 1) == 0) return true;
    return false;
}

Real SurfaceMap::maxHeight(const TexCoord& lo, const TexCoord& hi) const {
    if (empty() || height_scale_ == 0) return 0;
    const Lerp x0 = lerpAt(std::min(lo[0], hi[0]), width_),
               x1 = lerpAt(std::max(lo[0], hi[0]), width_);
    const Lerp y0 = lerpAt(std::min(lo[1], hi[1]), height_),
               y1 = lerpAt(std::max(lo[1], hi[1]), height_);
    int best = 0;
    for (int y = y0.i0; y <= y1.i1; ++y)
        for (int x = x0.i0; x <= x1.i1; ++x) best = std::max(best, int(channel(x, y, 0)));
    return height_scale_ * Real(best) / 255;
}

TexCoord texCoordAt(const std::array<TexCoord, 3>& c, Real u, Real v, Real w) {
    return {u * c[0][0] + v * c[1][0] + w * c[2][0], u * c[0][1] + v * c[1][1] + w * c[2][1]};
}

Vec3 mappedNormal(const Vec3& n_side, const Vec3& a, const Vec3& b, const Vec3& c,
                  const std::array<TexCoord, 3>& st, Real dh_ds, Real dh_dt) {
    // The height is h(s, t) with s and t linear over the triangle, so its gradient in the
    // triangle's plane is the vector g = alpha e1 + beta e2 whose dot products with the
    // edges are the height's changes along them: g . e_k = dh_ds ds_k + dh_dt dt_k.
    const Vec3 e1 = b - a, e2 = c - a;
    const Real g11 = e1.dot(e1), g12 = e1.dot(e2), g22 = e2.dot(e2);
    const Real det = g11 * g22 - g12 * g12;
    if (!(det > 1e-30 * g11 * g22) || (dh_ds == 0 && dh_dt == 0)) return n_side;
    const Real d1 = dh_ds * (st[1][0] - st[0][0]) + dh_dt * (st[1][1] - st[0][1]);
    const Real d2 = dh_ds * (st[2][0] - st[0][0]) + dh_dt * (st[2][1] - st[0][1]);
    const Real alpha = (g22 * d1 - g12 * d2) / det, beta = (g11 * d2 - g12 * d1) / det;
    const Vec3 n = n_side - (alpha * e1 + beta * e2);
    const Real len = n.norm();
    return len > 0 ? Vec3(n / len) : n_side;
}

}  // namespace tomato::contact
