#include "scene/checkpoint.h"

#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include "core/binary_stream.h"
#include "scene/scene_writer.h"

namespace tomato {

namespace {

constexpr char kMagic[8] = {'T', 'O', 'M', 'A', 'T', 'O', 'C', 'K'};
constexpr std::uint32_t kByteOrder = 0x01020304;
constexpr std::size_t kHeaderSize = 8 + 4 + 4 + 8 + 8 + 8;

void writeFrame(BinaryWriter& w, const FrameRecord& f) {
    w.i64(f.index), w.real(f.time), w.real(f.kinetic_energy), w.real(f.potential_energy);
    w.real(f.error_estimate), w.real(f.max_strain), w.i64(f.coupling_steps);
    w.real(f.wall_seconds);
    w.boolean(f.render_seconds.has_value());
    w.real(f.render_seconds.value_or(0));
    w.u64(f.cloths.size());
    for (const ClothFrameRecord& c : f.cloths) {
        w.string(c.name), w.i64(c.steps), w.real(c.dt_min), w.real(c.dt_max);
        w.boolean(c.contacts.has_value()), w.i64(c.contacts.value_or(0));
        w.boolean(c.intersections.has_value()), w.i64(c.intersections.value_or(0));
    }
    w.u64(f.fluids.size());
    for (const FluidFrameRecord& c : f.fluids) {
        w.string(c.name), w.i64(c.particles), w.i64(c.steps), w.real(c.dt_min), w.real(c.dt_max);
        w.real(c.max_density_error), w.real(c.mean_density_error);
    }
    w.boolean(f.contacts.has_value());
    w.i64(f.contacts.value_or(0)), w.i64(f.leaks.value_or(0));
    w.boolean(f.surface.has_value());
    const SurfaceFrameRecord s = f.surface.value_or(SurfaceFrameRecord{});
    w.i64(s.triangles), w.real(s.volume), w.real(s.volume_uncorrected);
    w.i64(s.samples_evaluated), w.i64(s.samples_corrected);
}

// A count read back before the items it counts: each item takes at least `least` bytes.
std::uint64_t itemCount(BinaryReader& r, std::size_t least, std::size_t left) {
    const std::uint64_t n = r.u64();
    if (n > left / least) throw corruptData("a count field (", n, ") is too large");
    return n;
}

FrameRecord readFrame(BinaryReader& r, std::size_t size) {
    FrameRecord f;
    f.index = int(r.i64()), f.time = r.real(), f.kinetic_energy = r.real();
    f.potential_energy = r.real(), f.error_estimate = r.real(), f.max_strain = r.real();
    f.coupling_steps = int(r.i64()), f.wall_seconds = r.real();
    const bool rendered = r.boolean();
    const Real render = r.real();
    if (rendered) f.render_seconds = render;
    f.cloths.resize(itemCount(r, 32, size));
    for (ClothFrameRecord& c : f.cloths) {
        c.name = r.string(), c.steps = int(r.i64()), c.dt_min = r.real(), c.dt_max = r.real();
        const bool has_contacts = r.boolean();
        const long long contacts = r.i64();
        if (has_contacts) c.contacts = contacts;
        const bool has_intersections = r.boolean();
        const long long intersections = r.i64();
        if (has_intersections) c.intersections = intersections;
    }
    f.fluids.resize(itemCount(r, 56, size));
    for (FluidFrameRecord& c : f.fluids) {
        c.name = r.string(), c.particles = int(r.i64()), c.steps = int(r.i64());
        c.dt_min = r.real(), c.dt_max = r.real();
        c.max_density_error = r.real(), c.mean_density_error = r.real();
    }
    const bool contact = r.boolean();
    const long long contacts = r.i64(), leaks = r.i64();
    if (contact) f.contacts = contacts, f.leaks = leaks;
    const bool surface = r.boolean();
    SurfaceFrameRecord s;
    s.triangles = int(r.i64()), s.volume = r.real(), s.volume_uncorrected = r.real();
    s.samples_evaluated = r.i64(), s.samples_corrected = r.i64();
    if (surface) f.surface = s;
    return f;
}

template <class T>
void putHeader(std::string& out, const T& v) {
    out.append(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
T getHeader(const std::string& in, std::size_t& pos) {
    T v;
    std::memcpy(&v, in.data() + pos, sizeof v);
    pos += sizeof v;
    return v;
}

}  // namespace

std::uint64_t sceneHash(const SceneDesc& scene) { return fnv1a64(writeScene(scene)); }

std::string encodeCheckpoint(const World& world, const RunProgress& progress) {
    BinaryWriter w;
    w.string(progress.scene_file);  // first: checkpointSceneFile reads it alone
    world.saveCheckpoint(w);
    const RunReport& r = progress.report;
    w.u64(r.frames.size());
    for (const FrameRecord& f : r.frames) writeFrame(w, f);
    w.boolean(progress.rib_camera.has_value());
    const CameraDesc cam = progress.rib_camera.value_or(CameraDesc{});
    w.vec3(cam.eye), w.vec3(cam.target), w.vec3(cam.up), w.real(cam.fov);
    w.i64(progress.checkpoint_every);
    w.i64(progress.threads);

    const std::string& payload = w.bytes();
    std::string out(kMagic, sizeof kMagic);
    putHeader(out, kCheckpointVersion);
    putHeader(out, kByteOrder);
    putHeader(out, sceneHash(world.scene()));
    putHeader(out, std::uint64_t(payload.size()));
    putHeader(out, fnv1a64(payload));
    out += payload;
    return out;
}

namespace {

// The payload of a checkpoint whose header and checksum are sound; hash: the scene's,
// or 0 not to check it.
std::string_view verifiedPayload(const std::string& bytes, const std::string& name,
                                 std::uint64_t scene_hash) {
    auto fail = [&](const std::string& what) {
        return CheckpointError("checkpoint " + name + ": " + what);
    };
    if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
        throw fail("not a tomato checkpoint (no TOMATOCK header)");
    if (bytes.size() < kHeaderSize) throw fail("truncated: the header is incomplete");
    std::size_t pos = sizeof kMagic;
    const auto version = getHeader<std::uint32_t>(bytes, pos);
    const auto order = getHeader<std::uint32_t>(bytes, pos);
    const auto hash = getHeader<std::uint64_t>(bytes, pos);
    const auto size = getHeader<std::uint64_t>(bytes, pos);
    const auto checksum = getHeader<std::uint64_t>(bytes, pos);
    if (order != kByteOrder) throw fail("written on a machine of another byte order");
    if (version != kCheckpointVersion)
        throw fail("format version " + std::to_string(version) + ", this tomato reads version " +
                   std::to_string(kCheckpointVersion) + "; resume with the tomato that wrote it");
    if (bytes.size() - kHeaderSize != size)
        throw fail("truncated or padded: the payload has " +
                   std::to_string(bytes.size() - kHeaderSize) + " bytes, the header says " +
                   std::to_string(size));
    const std::string_view payload(bytes.data() + kHeaderSize, size);
    if (fnv1a64(payload) != checksum) throw fail("damaged: the checksum does not match");
    if (scene_hash != 0 && hash != scene_hash)
        throw fail(
            "it belongs to another scene (or the scene was edited since); resume with the "
            "scene it was written for, or start the run afresh");
    return payload;
}

}  // namespace

std::string checkpointSceneFile(const std::string& bytes, const std::string& name) {
    try {
        BinaryReader r(verifiedPayload(bytes, name, 0));
        return r.string();
    } catch (const CorruptData& e) {
        throw CheckpointError("checkpoint " + name + ": inconsistent: " + e.what());
    }
}

void decodeCheckpoint(const std::string& bytes, const std::string& name, World& world,
                      RunProgress& progress) {
    auto fail = [&](const std::string& what) {
        return CheckpointError("checkpoint " + name + ": " + what);
    };
    const std::string_view payload = verifiedPayload(bytes, name, sceneHash(world.scene()));
    const std::size_t size = payload.size();
    try {
        BinaryReader r(payload);
        std::string scene_file = r.string();
        world.loadCheckpoint(r);
        RunProgress p;
        p.report.frames.resize(itemCount(r, 64, size));
        for (FrameRecord& f : p.report.frames) f = readFrame(r, size);
        const bool camera = r.boolean();
        CameraDesc cam;
        cam.eye = r.vec3(), cam.target = r.vec3(), cam.up = r.vec3(), cam.fov = r.real();
        if (camera) p.rib_camera = cam;
        p.checkpoint_every = int(r.i64());
        p.threads = int(r.i64());
        p.scene_file = std::move(scene_file);
        if (!r.atEnd()) throw corruptData("unexpected bytes after the last field");
        if (int(p.report.frames.size()) != world.frame())
            throw corruptData("the report has ", p.report.frames.size(),
                              " frames, the state is at frame ", world.frame());
        progress = std::move(p);
    } catch (const CorruptData& e) {
        throw fail(std::string("inconsistent: ") + e.what());
    } catch (const InputError& e) {
        throw fail(std::string("inconsistent with the scene: ") + e.what());
    }
}

std::string readCheckpointBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw CheckpointError("checkpoint " + path + ": cannot be opened");
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace tomato
