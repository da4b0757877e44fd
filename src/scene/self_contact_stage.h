#pragma once
// The World's cloth-against-cloth and self-contact stage (thesis sec. 5.3.3.2 and 6.2;
// docs/contact.md "Self-contact"): once per coupling step, after the cloths have
// predicted, it corrects their paths from ClothObject::startPositions() to the predicted
// positions with contact/cloth_collisions.h (CCD, impulses, rigid impact zones) and
// writes the corrections back through Cloth::correctVertex. At each frame's end it
// counts the intersecting triangle pairs with an independent triangle–triangle test
// (contact/triangle_intersection.h).
//
// Which pairs: a cloth with `self_contact on` against itself; any two cloths of a scene
// against each other (always on: two cloths in one scene are expected to meet).
#include <memory>
#include <vector>

#include "contact/cloth_collisions.h"
#include "core/timer.h"
#include "scene/cloth_object.h"
#include "scene/run_report.h"
#include "scene/scene_desc.h"

namespace tomato {

class SelfContactStage {
  public:
    // Whether a scene needs the stage: a cloth with self-contact or two cloths.
    static bool needed(const SceneDesc& scene);

    SelfContactStage(const SceneDesc& scene, std::vector<ClothObject>& cloths, StageTimes& stages);

    void run(std::vector<ClothObject>& cloths, Real h);
    // Fills the cloths' frame records (contacts, intersections) and starts a new frame.
    void endFrame(const std::vector<ClothObject>& cloths, std::vector<ClothFrameRecord>& records);

    // Counters since the start, for the benchmark.
    long long steps() const { return steps_; }
    long long failSafeSteps() const { return fail_safe_steps_; }
    long long contacts() const { return contacts_; }
    long long candidates() const { return candidates_; }

  private:
    std::unique_ptr<contact::ClothCollisions> solver_;
    std::vector<char> self_;
    StageTimes& stages_;
    std::size_t stage_ = 0, check_stage_ = 0;
    std::vector<long long> frame_contacts_;
    std::vector<Vec3Array> predicted_, velocity_change_;
    long long steps_ = 0, fail_safe_steps_ = 0, contacts_ = 0, candidates_ = 0;
};

}  // namespace tomato
