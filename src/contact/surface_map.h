#pragma once
// SurfaceMap: the composite map of a membrane or obstacle (thesis sec. 6.4, fig. 6.7), one
// RGB PNG whose channels are, per texel, in [0, 255]:
//   red   the height: the membrane thickened along its normal by red / 255 times the
//         map's height scale (m), sec. 6.4.1; its gradient is precomputed once into a
//         normal map (fig. 6.6, 6.7 d) and sampled like the height;
//   green the normal coefficient f_n of eq. 6.13 as green / 255, which scales the
//         restitution of a contact there; green 0 is a hole: there is no surface, things
//         pass through (sec. 6.4.2.1);
//   blue  the tangential coefficient f_t of eq. 6.13 as blue / 255, which scales the
//         object's friction cone there (sec. 6.4.2.2).
// A map all (0, 255, 255) therefore changes nothing. Alpha, if any, is ignored.
//
// Texture coordinates (s, t) are in image convention, as the renderer draws textures:
// s across the columns from the left, t down the rows from the top, [0, 1] over the whole
// image. A grid cloth's vertex (i, j) is at (i / (NX - 1), j / (NY - 1)); a mesh file's
// (u, v) is (u, 1 - v) (a file's v = 0 is the image's bottom row). Heights, coefficients
// and the normal map are sampled bilinearly between texel centres, clamped at the image's
// border; a hole is decided by the nearest texel alone, so a hole is crisp, pixel by pixel.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/types.h"

namespace tomato::contact {

using TexCoord = std::array<Real, 2>;  // (s, t), see above

// What the map says at one texture coordinate.
struct MapSample {
    bool hole = false;          // the nearest texel's green is 0
    Real height = 0;            // m (bilinear red / 255 times the height scale)
    Real normal_scale = 1;      // f_n, bilinear green / 255: scales the restitution
    Real tangential_scale = 1;  // f_t, bilinear blue / 255: scales the friction cone
    // The normal map: the height's gradient, m per unit of s and of t (bilinear).
    Real dh_ds = 0, dh_dt = 0;
};

class SurfaceMap {
  public:
    SurfaceMap() = default;
    // From decoded texels, row 0 the top row, 3 bytes (r, g, b) each; height_scale: m at
    // red 255 (>= 0). Throws InputError on a size that does not match or an empty image.
    SurfaceMap(int width, int height, std::vector<std::uint8_t> rgb, Real height_scale);
    // Reads a PNG with libpng; throws InputError naming `path` when it is missing,
    // unreadable or not a PNG.
    static SurfaceMap load(const std::string& path, Real height_scale);

    int width() const { return width_; }
    int height() const { return height_; }
    bool empty() const { return width_ == 0; }
    Real heightScale() const { return height_scale_; }

    MapSample sample(const TexCoord& st) const;
    bool isHole(const TexCoord& st) const;
    // True when a texel within `tolerance` (in texture coordinates) of st is a hole: the
    // leak check's lenient twin of isHole, so that a passage the response let through a
    // hole is never counted as a leak because of a point rounded across a texel border.
    bool isHoleNear(const TexCoord& st, Real tolerance) const;
    // The largest height (m) any point of the rectangle [lo, hi] can sample: the max over
    // the texels its bilinear samples read. Bounds the thickened surface for the CCD.
    Real maxHeight(const TexCoord& lo, const TexCoord& hi) const;

  private:
    std::uint8_t channel(int x, int y, int c) const {
        return rgb_[(std::size_t(y) * std::size_t(width_) + std::size_t(x)) * 3 + std::size_t(c)];
    }
    int width_ = 0, height_ = 0;
    Real height_scale_ = 0;
    std::vector<std::uint8_t> rgb_;
    std::vector<Real> dh_ds_, dh_dt_;  // the normal map, per texel
};

// The texture coordinate of the point u a + v b + w c of a triangle whose corners are at
// `corners` (barycentric interpolation).
TexCoord texCoordAt(const std::array<TexCoord, 3>& corners, Real u, Real v, Real w);

// The normal of the thickened surface at a point of triangle (a, b, c) whose corners lie
// at `corners` on the map, with the normal map's gradient (dh_ds, dh_dt) there, for a
// contact on the side `n_side` (the triangle's unit normal turned to where the point comes
// from). Sec. 6.4.1: the carrier's normal plus the normal map's vector, normalised; that
// vector is minus the height's gradient carried from texture space onto the triangle, so
// the result is the exact normal of the surface lifted by h along n_side over a flat
// carrier. A degenerate (zero-area) triangle gets n_side.
Vec3 mappedNormal(const Vec3& n_side, const Vec3& a, const Vec3& b, const Vec3& c,
                  const std::array<TexCoord, 3>& corners, Real dh_ds, Real dh_dt);

}  // namespace tomato::contact
