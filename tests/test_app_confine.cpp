// `tomato run --confine DIR`: a scene from someone else may read and write only inside
// DIR. Includes, meshes, maps, textures and the output folder that leave it through
// `..`, an absolute path or a symbolic link are refused (exit 2, nothing written), the
// error names the path, and no byte of the refused file appears in the output. An
// included file that is not a scene is named but never quoted.
#include <gtest/gtest.h>

#include "app_process.h"
#include "scene/scene_confinement.h"

using namespace tomato_test;

namespace {

// A secret outside the confinement folder whose content must never be echoed.
const char* kSecret = "s3cr3t_word_xyzzy:0:0:hidden:/root:/bin/bash\n";

class Confine : public TempDirTest {
  protected:
    void SetUp() override {
        TempDirTest::SetUp();
        jail_ = dir_ / "jail";
        fs::create_directories(jail_ / "meshes");
        secret_ = dir_ / "secret.txt";
        writeFile(secret_, kSecret);
        fs::copy_file(source("tests/data/scenes/meshes/quad.obj"), dir_ / "quad.obj");
        fs::copy_file(source("tests/data/scenes/meshes/quad.obj"), jail_ / "meshes" / "quad.obj");
        fs::copy_file(source("tests/data/scenes/maps/friction.png"), dir_ / "outside.png");
    }
    // Writes jail/scene.tomato with `body` inside the scene block; runs it confined.
    Result run(const std::string& body, const std::string& out = "") {
        writeFile(jail_ / "scene.tomato",
                  "scene \"s\" {\n  duration 0.1 fps 10\n" + body + "\n}\n");
        const std::string o = out.empty() ? (jail_ / "out").string() : out;
        return runTomato("run " + (jail_ / "scene.tomato").string() + " --out " + o +
                         " --confine " + jail_.string() + " --quiet");
    }
    void expectRefused(const Result& r, const std::string& path_shown) {
        EXPECT_EQ(r.status, 2) << r.output;
        EXPECT_NE(r.output.find(path_shown), std::string::npos) << r.output;
        EXPECT_NE(r.output.find("outside the confinement folder"), std::string::npos) << r.output;
        EXPECT_EQ(r.output.find("s3cr3t"), std::string::npos) << r.output;
        EXPECT_EQ(r.output.find("xyzzy"), std::string::npos) << r.output;
        EXPECT_FALSE(fs::exists(jail_ / "out" / "report.json"));
    }
    fs::path jail_, secret_;
};

const char* kCloth =
    R"(  cloth "c" { grid 3 3 size 0.2 0.2 center 0 1 0 integrator symplectic_euler dt 0.001 })";

}  // namespace

TEST_F(Confine, InsideTheFolderEverythingRuns) {
    const Result r = run(std::string(kCloth) + "\n  obstacle \"o\" { mesh \"meshes/quad.obj\" }");
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(fs::exists(jail_ / "out" / "report.json"));
}

TEST_F(Confine, IncludesOutsideAreRefusedUnread) {
    expectRefused(run("include \"../secret.txt\"\n" + std::string(kCloth)), "../secret.txt");
    expectRefused(run("include \"" + secret_.string() + "\"\n" + kCloth), secret_.string());
    fs::create_symlink(secret_, jail_ / "link.tomato");
    expectRefused(run("include \"link.tomato\"\n" + std::string(kCloth)), "link.tomato");
    fs::create_directory_symlink(dir_, jail_ / "up");
    expectRefused(run("include \"up/secret.txt\"\n" + std::string(kCloth)), "up/secret.txt");
}

TEST_F(Confine, MeshesMapsAndTexturesOutsideAreRefused) {
    expectRefused(run(std::string(kCloth) + "\n  obstacle \"o\" { mesh \"../quad.obj\" }"),
                  "../quad.obj");
    expectRefused(run(std::string(kCloth) + "\n  obstacle \"o\" { mesh \"" +
                      (dir_ / "quad.obj").string() + "\" }"),
                  (dir_ / "quad.obj").string());
    fs::create_symlink(dir_ / "quad.obj", jail_ / "meshes" / "sneaky.obj");
    expectRefused(run(std::string(kCloth) + "\n  obstacle \"o\" { mesh \"meshes/sneaky.obj\" }"),
                  "meshes/sneaky.obj");
    expectRefused(
        run("  cloth \"m\" { mesh \"../quad.obj\" integrator symplectic_euler dt 0.001 }"),
        "../quad.obj");
    expectRefused(run(std::string(kCloth).replace(std::string(kCloth).find("grid"), 0,
                                                  "texture \"../outside.png\" ")),
                  "../outside.png");
}

TEST_F(Confine, OutputOutsideIsRefused) {
    expectRefused(run(kCloth, (jail_ / ".." / "out").string()), "out");
    EXPECT_FALSE(fs::exists(dir_ / "out"));
    fs::create_directory_symlink(dir_, jail_ / "escape");
    expectRefused(run(kCloth, (jail_ / "escape" / "out2").string()), "escape/out2");
    EXPECT_FALSE(fs::exists(dir_ / "out2"));
    // The scene itself outside.
    writeFile(dir_ / "outside.tomato", "scene \"s\" {\n" + std::string(kCloth) + "\n}\n");
    const Result r = runTomato("run " + (dir_ / "outside.tomato").string() + " --out " +
                               (jail_ / "out").string() + " --confine " + jail_.string());
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.output.find("outside the confinement folder"), std::string::npos) << r.output;
}

TEST_F(Confine, AnIncludedFileThatIsNoSceneIsNamedNotQuoted) {
    // Unconfined, a file that is not a scene is still not echoed.
    writeFile(jail_ / "scene.tomato",
              "include \"" + secret_.string() + "\"\nscene \"s\" {\n" + kCloth + "\n}\n");
    const Result r = runTomato("check " + (jail_ / "scene.tomato").string());
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.output.find("is not a scene file"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(secret_.string()), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("s3cr3t"), std::string::npos) << r.output;
    if (fs::exists("/etc/passwd")) {
        writeFile(jail_ / "passwd.tomato",
                  "include \"/etc/passwd\"\nscene \"s\" {\n" + std::string(kCloth) + "\n}\n");
        const Result p = runTomato("check " + (jail_ / "passwd.tomato").string());
        EXPECT_EQ(p.status, 2);
        EXPECT_EQ(p.output.find("'root'"), std::string::npos) << p.output;
        EXPECT_NE(p.output.find("is not a scene file"), std::string::npos) << p.output;
    }
    // A long unknown word in a scene is quoted as a short excerpt only.
    writeFile(jail_ / "long.tomato", "scene \"s\" {\n  " + std::string(200, 'q') + " 1\n}\n");
    const Result l = runTomato("check " + (jail_ / "long.tomato").string());
    EXPECT_EQ(l.status, 2);
    EXPECT_EQ(l.output.find(std::string(25, 'q')), std::string::npos) << l.output;
}

TEST_F(Confine, InsideMeansComponentByComponent) {
    fs::create_directories(dir_ / "run");
    fs::create_directories(dir_ / "run2");
    EXPECT_TRUE(tomato::insideFolder((dir_ / "run" / "a.obj").string(), (dir_ / "run").string()));
    EXPECT_TRUE(tomato::insideFolder((dir_ / "run").string(), (dir_ / "run").string()));
    EXPECT_TRUE(
        tomato::insideFolder((dir_ / "run" / "x" / ".." / "a").string(), (dir_ / "run/").string()));
    EXPECT_FALSE(tomato::insideFolder((dir_ / "run2" / "a.obj").string(), (dir_ / "run").string()));
    EXPECT_FALSE(
        tomato::insideFolder((dir_ / "run" / ".." / "a.obj").string(), (dir_ / "run").string()));
    EXPECT_FALSE(tomato::insideFolder("/etc/passwd", (dir_ / "run").string()));
}
