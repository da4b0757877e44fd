#include "io/frame_files.h"

#include <iomanip>
#include <sstream>

#include "io/atomic_file.h"
#include "io/obj_writer.h"
#include "io/ply_writer.h"
#include "io/rib_writer.h"
#include "scene/world.h"

namespace tomato::io {

std::string frameName(const std::string& prefix, int frame, const std::string& ext) {
    std::ostringstream s;
    s << prefix << std::setw(4) << std::setfill('0') << frame << ext;
    return s.str();
}

void writeFrame(const World& world, const std::filesystem::path& dir, int frame, RibOutput& rib) {
    const SceneDesc& scene = world.scene();
    if (rib.on) {
        RibSettings s;
        s.width = scene.output.png_width;
        s.height = scene.output.png_height;
        if (!rib.camera) rib.camera = ribCamera(scene, sceneBounds(world), s.width, s.height);
        s.camera = *rib.camera;
        // The renderer's image is named after its RIB file, apart from OpenGL's frame_<frame>.png.
        s.image = frameName("frame_", frame, "_rib.png");
        std::ostringstream title;
        title << "Tomato scene \"" << scene.name << "\", frame " << frame
              << ", t = " << world.time() << " s";
        s.title = title.str();
        if (rib.caustics) {
            s.caustics = true;
            s.caustic_map = frameName("frame_", frame, ".cpm");
            // The light shader the beauty pass names, next to the files that use it.
            if (frame == 1)
                writeFileAtomically((dir / "causticlight.sl").string(),
                                    [](std::ostream& out) { out << causticlightShader(); });
        }
        writeRibFile((dir / frameName("frame_", frame, ".rib")).string(), world, frame, s);
    }
    if (scene.output.obj)
        for (const auto& c : world.cloths())
            writeObj((dir / frameName("cloth_" + c.name() + "_", frame, ".obj")).string(),
                     c.cloth().positions(), c.cloth().triangles(), true, c.name());
    if (const surface::SurfaceMesh* m = world.surfaceMesh()) {
        writeObj((dir / frameName("surface_", frame, ".obj")).string(), m->positions, m->normals,
                 m->triangles, "surface");
        if (scene.output.ply)
            writeMeshPly((dir / frameName("surface_", frame, ".ply")).string(), m->positions,
                         m->normals, m->triangles);
    }
    if (scene.output.ply)
        for (const auto& f : world.fluids())
            writeFluidPly((dir / frameName("fluid_" + f.name + "_", frame, ".ply")).string(),
                          f.fluid->positions(), f.fluid->velocities(), f.fluid->densities(),
                          f.fluid->pressures());
}

}  // namespace tomato::io
