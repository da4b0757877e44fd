#include "scene/self_contact_stage.h"

#include <algorithm>
#include <limits>

#include "contact/triangle_intersection.h"

namespace tomato {

bool SelfContactStage::needed(const SceneDesc& scene) {
    if (scene.cloths.size() >= 2) return true;
    return std::any_of(scene.cloths.begin(), scene.cloths.end(),
                       [](const ClothDesc& c) { return c.self_contact; });
}

SelfContactStage::SelfContactStage(const SceneDesc& scene, std::vector<ClothObject>& cloths,
                                   StageTimes& stages)
    : stages_(stages) {
    std::vector<contact::CollidingCloth> colliding;
    for (std::size_t k = 0; k < cloths.size(); ++k) {
        const ClothDesc& d = scene.cloths[k];
        const cloth::Cloth& c = cloths[k].cloth();
        colliding.push_back({&c.triangles(), &c.forceModel().inverseMasses(), d.thickness,
                             d.dynamic_friction, d.self_contact});
        self_.push_back(d.self_contact ? 1 : 0);
    }
    solver_ = std::make_unique<contact::ClothCollisions>(std::move(colliding),
                                                         contact::ClothCollisionSettings{});
    frame_contacts_.assign(cloths.size(), 0);
    stage_ = stages_.slot("self_contact");
    check_stage_ = stages_.slot("intersection_check");
}

void SelfContactStage::run(std::vector<ClothObject>& cloths, Real h) {
    ScopedStage stage(stages_, stage_);
    std::vector<const Vec3Array*> start;
    std::vector<Vec3Array*> predicted;
    predicted_.resize(cloths.size());
    for (std::size_t k = 0; k < cloths.size(); ++k) {
        start.push_back(&cloths[k].startPositions());
        predicted_[k] = cloths[k].cloth().positions();
        predicted.push_back(&predicted_[k]);
    }
    const contact::ClothCollisionStats st =
        solver_->solve(start, predicted, h, velocity_change_, frame_contacts_);
    for (std::size_t k = 0; k < cloths.size(); ++k) {
        cloth::Cloth& c = cloths[k].cloth();
        for (std::size_t i = 0; i < predicted_[k].size(); ++i)
            if (predicted_[k][i] != c.positions()[i] || velocity_change_[k][i] != Vec3::Zero())
                c.correctVertex(Index(i), predicted_[k][i],
                                c.velocities()[i] + velocity_change_[k][i]);
    }
    ++steps_;
    fail_safe_steps_ += st.zones > 0;
    contacts_ += st.contacts;
    candidates_ += st.candidates;
}

void SelfContactStage::endFrame(const std::vector<ClothObject>& cloths,
                                std::vector<ClothFrameRecord>& records) {
    ScopedStage stage(stages_, check_stage_);
    std::vector<contact::TriangleMeshView> meshes;
    for (const ClothObject& c : cloths)
        meshes.push_back({&c.cloth().positions(), &c.cloth().triangles()});
    const std::vector<long long> crossings = contact::countIntersections(meshes, self_);
    for (std::size_t k = 0; k < records.size() && k < cloths.size(); ++k) {
        records[k].contacts = records[k].contacts.value_or(0) + frame_contacts_[k];
        records[k].intersections = crossings[k];
    }
    std::fill(frame_contacts_.begin(), frame_contacts_.end(), 0);
}

}  // namespace tomato
