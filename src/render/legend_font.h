#pragma once
// The colour legend of the renderer: a vertical colour bar at the right edge with its
// title and range drawn in a 3x5 pixel font, as screen-space triangles (x, y in pixels
// from the bottom-left corner, then r, g, b). No font file, so nothing depends on the
// install path or on fonts being installed.
#include <Eigen/Core>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace tomato::render {

// Each glyph: 5 rows, top first, 3 bits each (4 = left column).
inline const unsigned char* glyph(char c) {
    static const struct {
        char c;
        unsigned char rows[5];
    } font[] = {
        {'0', {7, 5, 5, 5, 7}}, {'1', {2, 6, 2, 2, 7}}, {'2', {7, 1, 7, 4, 7}},
        {'3', {7, 1, 3, 1, 7}}, {'4', {5, 5, 7, 1, 1}}, {'5', {7, 4, 7, 1, 7}},
        {'6', {7, 4, 7, 5, 7}}, {'7', {7, 1, 1, 2, 2}}, {'8', {7, 5, 7, 5, 7}},
        {'9', {7, 5, 7, 1, 7}}, {'.', {0, 0, 0, 0, 2}}, {'-', {0, 0, 7, 0, 0}},
        {'+', {0, 2, 7, 2, 0}}, {'/', {1, 1, 2, 4, 4}}, {'a', {0, 6, 3, 5, 7}},
        {'c', {0, 7, 4, 4, 7}}, {'d', {1, 1, 7, 5, 7}}, {'e', {0, 7, 7, 4, 7}},
        {'g', {0, 7, 5, 7, 3}}, {'h', {4, 4, 7, 5, 5}}, {'i', {2, 0, 2, 2, 2}},
        {'k', {4, 5, 6, 5, 5}}, {'l', {6, 2, 2, 2, 7}}, {'m', {0, 7, 7, 5, 5}},
        {'n', {0, 6, 5, 5, 5}}, {'o', {0, 7, 5, 5, 7}}, {'p', {0, 7, 5, 7, 4}},
        {'r', {0, 7, 4, 4, 4}}, {'s', {0, 7, 6, 3, 7}}, {'t', {2, 7, 2, 2, 3}},
        {'u', {0, 5, 5, 5, 7}}, {'y', {0, 5, 7, 1, 7}}, {'P', {7, 5, 7, 4, 4}},
        {'e', {0, 7, 7, 4, 7}},
    };
    for (const auto& g : font)
        if (g.c == c) return g.rows;
    return nullptr;  // space and anything unknown: blank
}

inline void legendQuad(std::vector<float>& out, float x0, float y0, float x1, float y1,
                       const Eigen::Vector3f& c0,
                       const Eigen::Vector3f& c1) {  // c0 at the bottom, c1 at the top
    const float v[6][5] = {{x0, y0, c0.x(), c0.y(), c0.z()}, {x1, y0, c0.x(), c0.y(), c0.z()},
                           {x1, y1, c1.x(), c1.y(), c1.z()}, {x0, y0, c0.x(), c0.y(), c0.z()},
                           {x1, y1, c1.x(), c1.y(), c1.z()}, {x0, y1, c1.x(), c1.y(), c1.z()}};
    for (const auto& p : v) out.insert(out.end(), p, p + 5);
}

// Text whose top-left corner is at (x, y), s pixels per font pixel; returns its width.
inline float legendText(std::vector<float>& out, float x, float y, float s, const std::string& text,
                        bool measure_only = false) {
    const Eigen::Vector3f ink(0.08f, 0.08f, 0.10f);
    float cx = x;
    for (char c : text) {
        if (const unsigned char* rows = glyph(c); rows && !measure_only)
            for (int r = 0; r < 5; ++r)
                for (int b = 0; b < 3; ++b)
                    if (rows[r] & (4 >> b))
                        legendQuad(out, cx + b * s, y - (r + 1) * s, cx + (b + 1) * s, y - r * s,
                                   ink, ink);
        cx += 4 * s;
    }
    return cx - x - s;
}

inline std::string legendNumber(float v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", static_cast<double>(v));
    return buf;
}

inline void drawLegend(std::vector<float>& out, int width, int height, const std::string& title,
                       float lo, float hi, const std::function<Eigen::Vector3f(float)>& ramp) {
    const float s = std::max(1.0f, std::floor(static_cast<float>(height) / 240.0f));
    const float bar_w = 6 * s, x1 = static_cast<float>(width) - 8 * s, x0 = x1 - bar_w;
    const float y0 = 0.2f * static_cast<float>(height), y1 = 0.8f * static_cast<float>(height);
    const int steps = 32;
    for (int i = 0; i < steps; ++i) {
        const float a = static_cast<float>(i) / steps, b = static_cast<float>(i + 1) / steps;
        legendQuad(out, x0, y0 + a * (y1 - y0), x1, y0 + b * (y1 - y0), ramp(a), ramp(b));
    }
    const std::string top = legendNumber(hi), bottom = legendNumber(lo);
    const float tw = legendText(out, 0, 0, s, top, true),
                bw = legendText(out, 0, 0, s, bottom, true);
    legendText(out, x0 - 2 * s - tw, y1 + 2.5f * s, s, top);
    legendText(out, x0 - 2 * s - bw, y0 + 2.5f * s, s, bottom);
    const float ttw = legendText(out, 0, 0, s, title, true);
    legendText(out, std::min(x1 - ttw, x0 - 2 * s - tw), y1 + 10 * s, s, title);
}

}  // namespace tomato::render
