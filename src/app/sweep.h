#pragma once
// Parameter sweeps (`tomato sweep`, docs/cluster.md): the product of the values given
// with --set expanded into scene variants, each a complete scene written by the scene
// writer, and the runs of those variants handed to a runner (this process, GNU parallel
// or a Slurm job array) as independent jobs, each `tomato run` into its own folder.
//
// A PATH names one value of the scene as the scene language spells it:
//   duration, fps, gravity (or scene.duration ...)         the scene's own values
//   cloth.NAME.KEY    fluid.NAME.KEY    obstacle.NAME.KEY  a keyword of that object
//   fluid.NAME.emitterK.KEY                                a keyword of its K-th emitter
//   camera.KEY        light.K.KEY       output.KEY         the view and outputs
// KEY is any keyword the block accepts (docs/scene-language.md); the value is written
// as in a scene ("0 -3 0" for a vector, "backward_euler" for a word). Where a keyword
// takes a word and a number (`damping projected 0.05`), a number replaces the number
// and a word the word.
#include <string>
#include <utility>
#include <vector>

#include "scene/scene_desc.h"

namespace tomato::app {

struct SweepSetting {
    std::string path;
    std::vector<std::string> values;
};

// "PATH=V1,V2,..." -> setting; throws InputError on a missing '=' or an empty value.
SweepSetting parseSweepSetting(const std::string& arg);

// The scene with `path` set to `value`, as scene text (the writer's, re-read and
// re-written, so it is canonical and validated). `text` is writer output; `filename`
// anchors relative paths. Throws InputError naming the path: an unknown object or
// keyword, or a value the scene language or its validation refuses.
std::string setSceneValue(const std::string& text, const std::string& filename,
                          const std::string& path, const std::string& value);

struct SweepVariant {
    int index = 0;  // 1-based: variants/NNNN.tomato, runs/NNNN, Slurm's array index
    std::vector<std::pair<std::string, std::string>> parameters;  // path -> value, in --set order
    std::string text;                                             // the scene, written
};

// Every combination, the last --set varying fastest. `text` is the base scene as the
// writer prints it. Throws InputError (the first bad path or value).
std::vector<SweepVariant> expandSweep(const std::string& text, const std::string& filename,
                                      const std::vector<SweepSetting>& settings);

// "0007" for 7.
std::string variantId(int index);

}  // namespace tomato::app
