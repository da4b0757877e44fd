#pragma once
// The keywords each block of the scene language accepts, in the order the reference
// (docs/scene-language.md) lists them. Used for "unknown keyword" messages (with a
// nearest-spelling suggestion) and by the tests that keep the docs complete.
#include <string>
#include <string_view>
#include <vector>

namespace tomato {

struct KeywordBlock {
    std::string_view block;  // "scene", "cloth", ... ("file" for the top level)
    std::vector<std::string_view> keywords;
};

const std::vector<KeywordBlock>& sceneKeywordBlocks();
const KeywordBlock* findKeywordBlock(std::string_view block);

// The keyword of `block` nearest to `word` (edit distance <= 2), or empty.
std::string_view nearestKeyword(std::string_view block, std::string_view word);

}  // namespace tomato
