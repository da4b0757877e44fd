#pragma once
// How the viewport shows the scene (View > Display), as settings of the renderer of
// src/render:
//   shaded:        lit triangles, particles as spheres (what `tomato run --png` draws);
//   wireframe:     the triangles of cloths, obstacles and the surface as their edges;
//   velocity:      cloths and particles coloured by their speed, with a colour bar;
//   particles:     cloths as their vertices (the mass-spring model's particles) and the
//                  fluid as its particles;
//   fluid surface: the liquid as its surface (display_surface.h) instead of particles.
#include <array>

#include "render/renderer.h"

namespace tomato::studio {

enum class DisplayMode { Shaded, Wireframe, Velocity, Particles, Surface };

inline constexpr std::array<const char*, 5> kDisplayModeNames = {
    "shaded", "wireframe", "velocity colour", "particles", "fluid surface"};

// Sets what the mode decides in `s`; the particle colour of the other modes is the
// user's (View > Particle colour).
inline void applyDisplayMode(DisplayMode mode, render::RenderSettings& s) {
    s.wireframe = mode == DisplayMode::Wireframe;
    s.cloth_vertices = mode == DisplayMode::Particles;
    s.cloth_color = mode == DisplayMode::Velocity ? ClothColor::Velocity : ClothColor::Plain;
    if (mode == DisplayMode::Velocity) s.particle_color = ParticleColor::Speed;
}

}  // namespace tomato::studio
