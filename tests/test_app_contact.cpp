// `tomato run` end to end on a scene with contact: report.json lists the broad_phase and
// contact stages and every frame's contacts and leaks (zero); a cloth-only scene has
// neither the stages nor the keys; a cloth on obstacles has the cloth_contact stage and
// each cloth's contacts per frame (docs/contact.md, docs/user-guide.md).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {

int tomato(const std::string& args) {
    const std::string cmd = std::string(TOMATO_BINARY) + " " + args + " 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return -1;
    std::array<char, 4096> buf;
    while (fread(buf.data(), 1, buf.size(), p) > 0) {
    }
    const int raw = pclose(p);
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

nlohmann::json runReport(const std::string& scene, const std::string& name, int frames) {
    const fs::path dir = fs::temp_directory_path() / ("tomato_contact_" + name);
    fs::remove_all(dir);
    EXPECT_EQ(tomato("run " + scene + " --out " + dir.string() + " --frames " +
                     std::to_string(frames) + " --quiet"),
              0);
    std::ifstream in(dir / "report.json");
    nlohmann::json j = nlohmann::json::parse(in);
    fs::remove_all(dir);
    return j;
}

bool hasStage(const nlohmann::json& j, const std::string& name) {
    for (const auto& s : j["stages"])
        if (s["name"] == name) return true;
    return false;
}

}  // namespace

TEST(RunContact, PourReportsContactsAndNoLeaks) {
    const nlohmann::json j = runReport(
        std::string(TOMATO_SOURCE_DIR) + "/tests/data/scenes/pour_short.tomato", "pour", 5);
    EXPECT_EQ(j["status"], "ok");
    EXPECT_TRUE(hasStage(j, "broad_phase"));
    EXPECT_TRUE(hasStage(j, "contact"));
    // The liquid rests on the cloth's boundary samples (docs/fluid.md "Moving samples"),
    // so the contacts are what the CCD still had to stop: none or few.
    for (const auto& f : j["frames"]) {
        ASSERT_TRUE(f.contains("contacts")) << f;
        ASSERT_TRUE(f.contains("leaks")) << f;
        EXPECT_EQ(f["leaks"], 0);
        EXPECT_GE(f["contacts"].get<long long>(), 0) << f;
    }
}

TEST(RunContact, ClothOnlySceneHasNoContactStage) {
    const nlohmann::json j =
        runReport(std::string(TOMATO_SOURCE_DIR) + "/scenes/handkerchief.tomato", "cloth", 2);
    EXPECT_FALSE(hasStage(j, "broad_phase"));
    EXPECT_FALSE(hasStage(j, "contact"));
    EXPECT_FALSE(hasStage(j, "cloth_contact"));
    for (const auto& f : j["frames"]) {
        EXPECT_FALSE(f.contains("contacts"));
        EXPECT_FALSE(f.contains("leaks"));
        EXPECT_FALSE(f["cloths"][0].contains("contacts"));
    }
}

TEST(RunContact, ClothOnBoxesReportsEachClothsContacts) {
    // The sheet reaches the boxes in its ninth frame.
    const nlohmann::json j =
        runReport(std::string(TOMATO_SOURCE_DIR) + "/scenes/sheet_on_boxes.tomato", "sheet", 12);
    EXPECT_EQ(j["status"], "ok");
    EXPECT_TRUE(hasStage(j, "cloth_contact"));
    EXPECT_FALSE(hasStage(j, "contact"));  // no fluid: no particle contact stage
    long long contacts = 0;
    for (const auto& f : j["frames"]) {
        EXPECT_FALSE(f.contains("contacts"));
        ASSERT_TRUE(f["cloths"][0].contains("contacts")) << f;
        contacts += f["cloths"][0]["contacts"].get<long long>();
    }
    EXPECT_GT(contacts, 0);
}
