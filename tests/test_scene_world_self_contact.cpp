// Cloth self-contact and cloth–cloth contact in the World (scene/self_contact_stage.h):
// the folding cloth (a sheet held along one line, both sides swinging together) and a
// sheet dropped on a pinned one have no triangle–triangle intersection in any frame;
// one and two threads give the same run; the scene keywords parse, write and validate.
#include <gtest/gtest.h>
#include <omp.h>

#include <string>

#include "contact/triangle_intersection.h"
#include "scene/scene_parser.h"
#include "scene/scene_validation.h"
#include "scene/scene_writer.h"
#include "scene/world.h"

namespace tomato {
namespace {

// scenes/folding_cloth.tomato (a sheet doubled over, its bottom layer held at both
// ends) for `duration` seconds: the top layer lands on the bottom one after 0.13 s.
SceneDesc foldingScene(Real duration, bool self_contact = true) {
    SceneDesc s = parseSceneFile(std::string(TOMATO_SOURCE_DIR) + "/scenes/folding_cloth.tomato");
    s.duration = duration;
    s.cloths[0].self_contact = self_contact;
    return s;
}

TEST(SelfContact, FoldingClothNeverIntersects) {
    World w(foldingScene(0.25));
    ASSERT_NE(w.selfContactStage(), nullptr);
    long long contacts = 0;
    for (int f = 0; f < w.scene().frameCount(); ++f) {
        const FrameRecord r = w.advanceFrame();
        ASSERT_EQ(r.cloths.size(), 1u);
        ASSERT_TRUE(r.cloths[0].intersections.has_value());
        EXPECT_EQ(*r.cloths[0].intersections, 0) << "frame " << r.index;
        contacts += r.cloths[0].contacts.value_or(0);
    }
    // The layers met: there were contacts to resolve.
    EXPECT_GT(contacts, 0);
    const SelfContactStage& st = *w.selfContactStage();
    std::printf("folding cloth: %lld steps, %lld contacts, %lld with the fail-safe\n", st.steps(),
                st.contacts(), st.failSafeSteps());
}

TEST(SelfContact, WithoutItTheFoldIntersects) {
    // The reference: the same fold with self_contact off (no stage) crosses itself, as
    // the same triangle test counts, so the test above is one that can fail.
    World w(foldingScene(0.25, false));
    EXPECT_EQ(w.selfContactStage(), nullptr);
    long long worst = 0;
    for (int f = 0; f < w.scene().frameCount(); ++f) {
        w.advanceFrame();
        const cloth::Cloth& c = w.cloths()[0].cloth();
        worst = std::max(worst,
                         contact::countIntersections({{&c.positions(), &c.triangles()}}, {1})[0]);
    }
    EXPECT_GT(worst, 0);
}

TEST(SelfContact, SheetDroppedOnAPinnedSheetStaysApart) {
    const std::string text =
        "scene \"two\" { duration 0.8 fps 30 gravity 0 -9.81 0\n"
        "  cloth \"lower\" { grid 10 10 size 0.4 0.4 center 0 1 0 mass 0.1 stretch 1000 shear 100"
        " bend 5 damping projected 0.05 pin corners integrator symplectic_euler dt 0.0002 }\n"
        "  cloth \"upper\" { grid 9 9 size 0.3 0.3 center 0.02 1.06 0.01 mass 0.05 stretch 1000"
        " shear 100 bend 5 damping projected 0.05 friction 0.3 0.2 integrator symplectic_euler"
        " dt 0.0002 }\n}\n";
    World w(parseSceneString(text));
    long long contacts = 0;
    for (int f = 0; f < w.scene().frameCount(); ++f) {
        const FrameRecord r = w.advanceFrame();
        for (const ClothFrameRecord& c : r.cloths) {
            EXPECT_EQ(c.intersections.value_or(-1), 0) << c.name << " frame " << r.index;
            contacts += c.contacts.value_or(0);
        }
    }
    EXPECT_GT(contacts, 0);
    // The upper sheet rests on the lower one: its lowest vertex stays above the lower
    // sheet's lowest point.
    Real lower_min = 1e9, upper_min = 1e9;
    for (const Vec3& x : w.cloths()[0].cloth().positions()) lower_min = std::min(lower_min, x.y());
    for (const Vec3& x : w.cloths()[1].cloth().positions()) upper_min = std::min(upper_min, x.y());
    EXPECT_GT(upper_min, lower_min);
}

TEST(SelfContact, OneAndTwoThreadsGiveTheSameRun) {
    const int saved = omp_get_max_threads();
    Vec3Array result[2];
    long long contacts[2] = {0, 0};
    for (int threads : {1, 2}) {
        omp_set_num_threads(threads);
        World w(foldingScene(0.2));
        for (int f = 0; f < w.scene().frameCount(); ++f) w.advanceFrame();
        result[threads - 1] = w.cloths()[0].cloth().positions();
        contacts[threads - 1] = w.selfContactStage()->contacts();
    }
    omp_set_num_threads(saved);
    EXPECT_GT(contacts[0], 0);
    EXPECT_EQ(contacts[0], contacts[1]);
    EXPECT_EQ(result[0], result[1]);
}

TEST(SelfContact, KeywordsParseWriteAndValidate) {
    const SceneDesc s = parseSceneString(
        "scene \"k\" { cloth \"c\" { grid 4 4 size 1 1 center 0 0 0 thickness 0.003 "
        "self_contact on } }");
    EXPECT_TRUE(s.cloths[0].self_contact);
    EXPECT_DOUBLE_EQ(s.cloths[0].thickness, 0.003);
    const SceneDesc again = parseSceneString(writeScene(s));
    EXPECT_TRUE(again.cloths[0].self_contact);
    EXPECT_DOUBLE_EQ(again.cloths[0].thickness, 0.003);
    // Defaults: off, 1 mm, and the writer leaves both out.
    const SceneDesc plain =
        parseSceneString("scene \"p\" { cloth \"c\" { grid 4 4 size 1 1 center 0 0 0 } }");
    EXPECT_FALSE(plain.cloths[0].self_contact);
    EXPECT_DOUBLE_EQ(plain.cloths[0].thickness, 0.001);
    EXPECT_EQ(writeScene(plain).find("thickness"), std::string::npos);
    EXPECT_EQ(writeScene(plain).find("self_contact"), std::string::npos);
    // A bad thickness and a bad switch are errors.
    SceneDesc bad = plain;
    bad.cloths[0].thickness = -1;
    const auto d = validateScene(bad);
    ASSERT_FALSE(d.empty());
    EXPECT_NE(d[0].message.find("thickness"), std::string::npos);
    EXPECT_THROW(parseSceneString("scene \"p\" { cloth \"c\" { grid 4 4 self_contact maybe } }"),
                 InputError);
}

}  // namespace
}  // namespace tomato
