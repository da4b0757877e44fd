#include "io/report_writer.h"

#include <cmath>

#include "io/atomic_file.h"

namespace tomato::io {

namespace {
nlohmann::json number(double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}
}  // namespace

nlohmann::json toJson(const RunReport& r) {
    nlohmann::json j;
    j["scene"] = r.scene;
    j["status"] = r.status;
    j["message"] = r.message;
    j["steps"] = r.steps;
    j["coupling_steps"] = r.coupling_steps;
    j["simulated_seconds"] = number(r.simulated_seconds);
    j["wall_seconds"] = number(r.wall_seconds);
    j["threads"] = r.threads;
    j["stages"] = nlohmann::json::array();
    for (const auto& s : r.stages)
        j["stages"].push_back({{"name", s.name}, {"seconds", number(s.seconds)}});
    j["frames"] = nlohmann::json::array();
    for (const auto& f : r.frames) {
        nlohmann::json cloths = nlohmann::json::array();
        for (const auto& c : f.cloths) {
            cloths.push_back({{"name", c.name},
                              {"steps", c.steps},
                              {"dt_min", number(c.dt_min)},
                              {"dt_max", number(c.dt_max)}});
            // Only when the scene has cloth contact.
            if (c.contacts) cloths.back()["contacts"] = *c.contacts;
        }
        nlohmann::json fluids = nlohmann::json::array();
        for (const auto& fl : f.fluids)
            fluids.push_back({{"name", fl.name},
                              {"particles", fl.particles},
                              {"steps", fl.steps},
                              {"dt_min", number(fl.dt_min)},
                              {"dt_max", number(fl.dt_max)},
                              {"max_density_error", number(fl.max_density_error)},
                              {"mean_density_error", number(fl.mean_density_error)}});
        j["frames"].push_back({{"index", f.index},
                               {"time", number(f.time)},
                               {"kinetic_energy", number(f.kinetic_energy)},
                               {"potential_energy", number(f.potential_energy)},
                               {"error_estimate", number(f.error_estimate)},
                               {"max_strain", number(f.max_strain)},
                               {"coupling_steps", f.coupling_steps},
                               {"wall_seconds", number(f.wall_seconds)},
                               {"cloths", cloths},
                               {"fluids", fluids}});
        // Only when the frame was rendered (PNG), so reports without frames keep their shape.
        if (f.render_seconds) j["frames"].back()["render_seconds"] = number(*f.render_seconds);
        // Only when the fluid surface was extracted (output { surface }).
        if (f.surface)
            j["frames"].back()["surface"] = {
                {"triangles", f.surface->triangles},
                {"volume", number(f.surface->volume)},
                {"volume_uncorrected", number(f.surface->volume_uncorrected)},
                {"samples_evaluated", f.surface->samples_evaluated},
                {"samples_corrected", f.surface->samples_corrected}};
        // Only when the scene has a contact stage (a fluid and something to collide with).
        if (f.contacts) j["frames"].back()["contacts"] = *f.contacts;
        if (f.leaks) j["frames"].back()["leaks"] = *f.leaks;
    }
    j["events"] = r.events;
    return j;
}

void writeReport(const std::string& path, const RunReport& report) {
    const std::string text = toJson(report).dump(2) + "\n";
    writeFileAtomically(path, [&](std::ostream& out) { out << text; });
}

}  // namespace tomato::io
