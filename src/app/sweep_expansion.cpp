// Sweep expansion (app/sweep.h): values are set by editing the writer's text of the
// scene, token by token, and reading it back. The writer prints every value of an object
// (defaults included), one keyword followed by its values, so a keyword is found in its
// block and the tokens up to the next keyword are its value; the parser and validation
// then judge the new value exactly as they judge a scene file.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <iomanip>
#include <sstream>

#include "app/sweep.h"
#include "core/error.h"
#include "scene/scene_keywords.h"
#include "scene/scene_parser.h"
#include "scene/scene_writer.h"

namespace tomato::app {

namespace {

struct Token {
    std::size_t begin, end;  // byte range in the text
    int line;
    enum Kind { Word, String, Open, Close } kind;
    std::string text;  // a word's text, a string's unquoted content
};

std::vector<Token> tokenize(const std::string& s) {
    std::vector<Token> out;
    int line = 1;
    for (std::size_t i = 0; i < s.size();) {
        const char c = s[i];
        if (c == '\n') {
            ++line, ++i;
        } else if (std::isspace(static_cast<unsigned char>(c))) {
            ++i;
        } else if (c == '#') {
            while (i < s.size() && s[i] != '\n') ++i;
        } else if (c == '{' || c == '}') {
            out.push_back({i, i + 1, line, c == '{' ? Token::Open : Token::Close, {}});
            ++i;
        } else if (c == '"') {
            Token t{i, i, line, Token::String, {}};
            ++i;
            while (i < s.size() && s[i] != '"') {
                if (s[i] == '\\' && i + 1 < s.size()) ++i;
                t.text += s[i++];
            }
            t.end = ++i;
            out.push_back(std::move(t));
        } else {
            const std::size_t b = i;
            while (i < s.size() && !std::isspace(static_cast<unsigned char>(s[i])) && s[i] != '{' &&
                   s[i] != '}' && s[i] != '"' && s[i] != '#')
                ++i;
            out.push_back({b, i, line, Token::Word, s.substr(b, i - b)});
        }
    }
    return out;
}

bool isNumber(const std::string& w) {
    double v;
    const auto [p, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
    return ec == std::errc() && p == w.data() + w.size();
}

std::vector<std::string> words(const std::string& v) {
    std::istringstream in(v);
    std::vector<std::string> out;
    for (std::string w; in >> w;) out.push_back(w);
    return out;
}

bool isKeyword(std::string_view block, const std::string& w) {
    const KeywordBlock* b = findKeywordBlock(block);
    if (!b) return false;
    for (std::string_view k : b->keywords)
        if (k == w) return true;
    return false;
}

std::string keywordList(std::string_view block) {
    std::string out;
    if (const KeywordBlock* b = findKeywordBlock(block))
        for (std::string_view k : b->keywords) out += (out.empty() ? "" : ", ") + std::string(k);
    return out;
}

// Index of the token closing the block opened at `open`.
std::size_t closing(const std::vector<Token>& t, std::size_t open) {
    int depth = 0;
    for (std::size_t k = open; k < t.size(); ++k) {
        if (t[k].kind == Token::Open) ++depth;
        if (t[k].kind == Token::Close && --depth == 0) return k;
    }
    return t.size();
}

InputError pathError(const std::string& path, const std::string& what) {
    return InputError("--set " + path + ": " + what);
}

// The value's words, quoted where the written value was a string.
std::string spelled(const std::string& value, bool quoted) {
    if (!quoted) return value;
    if (value.size() >= 2 && value.front() == '"' && value.back() == '"') return value;
    return quoteString(value);
}

}  // namespace

std::string variantId(int index) {
    std::ostringstream s;
    s << std::setw(4) << std::setfill('0') << index;
    return s.str();
}

SweepSetting parseSweepSetting(const std::string& arg) {
    const std::size_t eq = arg.find('=');
    if (eq == std::string::npos || eq == 0)
        throw InputError("--set " + arg +
                         ": expected PATH=V1,V2,... (e.g. cloth.hanky.stretch=1000,2000)");
    SweepSetting s;
    s.path = arg.substr(0, eq);
    std::string rest = arg.substr(eq + 1);
    std::size_t start = 0;
    for (;;) {
        const std::size_t comma = rest.find(',', start);
        std::string v =
            rest.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        if (words(v).empty())
            throw InputError("--set " + s.path + ": an empty value in '" + rest + "'");
        s.values.push_back(v);
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return s;
}

std::string setSceneValue(const std::string& text, const std::string& filename,
                          const std::string& path, const std::string& value) {
    const std::vector<Token> t = tokenize(text);
    // Split the path: kind, name (may hold dots), [emitterK | light index], key.
    std::vector<std::string> parts;
    for (std::size_t b = 0;;) {
        const std::size_t d = path.find('.', b);
        parts.push_back(path.substr(b, d == std::string::npos ? std::string::npos : d - b));
        if (d == std::string::npos) break;
        b = d + 1;
    }
    if (parts.size() == 1) parts.insert(parts.begin(), "scene");
    const std::string kind = parts.front(), key = parts.back();
    if (key.empty()) throw pathError(path, "no keyword after the last '.'");

    // The scene block.
    std::size_t scene_open = t.size();
    for (std::size_t k = 0; k + 2 < t.size(); ++k)
        if (t[k].kind == Token::Word && t[k].text == "scene" && t[k + 2].kind == Token::Open) {
            scene_open = k + 2;
            break;
        }
    if (scene_open == t.size()) throw pathError(path, "the scene text has no scene block");
    const std::size_t scene_close = closing(t, scene_open);

    // [first, last): the tokens of the block (or emitter) the key is looked for in, at its
    // own depth; `block` names its keyword list.
    std::size_t first = scene_open + 1, last = scene_close;
    std::string block = "scene";
    std::string what = "the scene";
    auto findObject = [&](const std::string& name) {
        std::vector<std::string> seen;
        int depth = 0;
        for (std::size_t k = scene_open + 1; k < scene_close; ++k) {
            if (t[k].kind == Token::Open) ++depth;
            if (t[k].kind == Token::Close) --depth;
            if (depth != 0 || t[k].kind != Token::Word || t[k].text != kind) continue;
            if (k + 2 < t.size() && t[k + 1].kind == Token::String &&
                t[k + 2].kind == Token::Open) {
                seen.push_back(t[k + 1].text);
                if (t[k + 1].text == name) return k + 2;
            }
        }
        std::string list;
        for (const auto& s : seen) list += (list.empty() ? "" : ", ") + s;
        throw pathError(path, "the scene has no " + kind + " named '" + name + "'" +
                                  (list.empty() ? " (it has none)" : " (it has: " + list + ")"));
    };
    auto findUnnamed = [&](std::size_t nth) {
        std::size_t count = 0;
        int depth = 0;
        for (std::size_t k = scene_open + 1; k < scene_close; ++k) {
            if (t[k].kind == Token::Open) ++depth;
            if (t[k].kind == Token::Close) --depth;
            if (depth == 0 && t[k].kind == Token::Word && t[k].text == kind && k + 1 < t.size() &&
                t[k + 1].kind == Token::Open && ++count == nth)
                return k + 1;
        }
        throw pathError(path, "the scene has no " +
                                  (nth > 1 ? std::to_string(nth) + "th " : std::string()) + kind +
                                  " block");
    };
    if (kind == "scene") {
        if (parts.size() != 2)
            throw pathError(path, "a scene value is scene.KEY (e.g. scene.duration)");
    } else if (kind == "cloth" || kind == "fluid" || kind == "obstacle") {
        if (parts.size() < 3)
            throw pathError(path, "expected " + kind + ".NAME.KEY (e.g. cloth.hanky.stretch)");
        // An emitter: fluid.NAME.emitterK.KEY.
        std::size_t emitter = 0;
        std::size_t name_end = parts.size() - 1;
        if (kind == "fluid" && parts.size() >= 4 &&
            parts[parts.size() - 2].rfind("emitter", 0) == 0) {
            const std::string n = parts[parts.size() - 2].substr(7);
            if (n.empty() || !std::all_of(n.begin(), n.end(), ::isdigit) || std::stoul(n) == 0)
                throw pathError(path, "an emitter is named emitterK, K = 1, 2, ...");
            emitter = std::stoul(n);
            name_end = parts.size() - 2;
        }
        std::string name = parts[1];
        for (std::size_t k = 2; k < name_end; ++k) name += "." + parts[k];
        const std::size_t open = findObject(name);
        first = open + 1, last = closing(t, open);
        block = kind;
        what = kind + " '" + name + "'";
        if (emitter) {
            std::size_t count = 0, at = last;
            for (std::size_t k = first; k < last; ++k)
                if (t[k].kind == Token::Word &&
                    (t[k].text == "block" || t[k].text == "sphere" || t[k].text == "nozzle") &&
                    ++count == emitter) {
                    at = k;
                    break;
                }
            if (at == last)
                throw pathError(path, what + " has " + std::to_string(count) + " emitter(s), not " +
                                          std::to_string(emitter));
            block = t[at].text;
            what += " emitter " + std::to_string(emitter) + " (" + block + ")";
            first = at + 1;
            // The writer puts the emitters last: this one ends at the next.
            for (std::size_t k = first; k < last; ++k)
                if (t[k].kind == Token::Word &&
                    (t[k].text == "block" || t[k].text == "sphere" || t[k].text == "nozzle")) {
                    last = k;
                    break;
                }
        }
    } else if (kind == "camera" || kind == "output") {
        if (parts.size() != 2) throw pathError(path, "expected " + kind + ".KEY");
        const std::size_t open = findUnnamed(1);
        first = open + 1, last = closing(t, open), block = kind, what = "the " + kind;
    } else if (kind == "light") {
        if (parts.size() != 3 || parts[1].empty() ||
            !std::all_of(parts[1].begin(), parts[1].end(), ::isdigit) || std::stoul(parts[1]) == 0)
            throw pathError(path, "expected light.K.KEY, K = 1, 2, ... (the K-th light)");
        const std::size_t open = findUnnamed(std::stoul(parts[1]));
        first = open + 1, last = closing(t, open), block = kind, what = "light " + parts[1];
    } else {
        throw pathError(path,
                        "unknown kind '" + kind +
                            "'; a path starts with scene, cloth, fluid, obstacle, camera, "
                            "light or output (or is a scene keyword: duration, fps, gravity)");
    }
    if (!isKeyword(block, key) || (block == "scene" && isKeyword("file", key)) ||
        (block == "scene" && (key == "cloth" || key == "fluid" || key == "obstacle" ||
                              key == "camera" || key == "light" || key == "output")))
        throw pathError(path, what + " has no value '" + key + "' (" + block +
                                  " keywords: " + keywordList(block) + ")");

    // The key at the block's own depth, and its written value: the tokens up to the next
    // keyword of the block, the end of the line or a brace.
    std::size_t at = last;
    int depth = 0;
    for (std::size_t k = first; k < last; ++k) {
        if (t[k].kind == Token::Open) ++depth;
        if (t[k].kind == Token::Close) --depth;
        if (depth == 0 && t[k].kind == Token::Word && t[k].text == key) {
            at = k;
            break;
        }
    }
    const std::vector<std::string> v = words(value);
    std::string out;
    if (at == last) {
        // Not written (an empty texture, a flag that is off): added at the block's end.
        const std::size_t insert = t[last].kind == Token::Close ? t[last].begin : t[last - 1].end;
        const bool path_value = key == "mesh" || key == "texture" || key == "maps";
        out = text.substr(0, insert) + " " + key + " " + spelled(value, path_value) + " " +
              text.substr(insert);
    } else {
        std::vector<std::size_t> span;
        for (std::size_t k = at + 1; k < last; ++k) {
            if (t[k].kind == Token::Open || t[k].kind == Token::Close || t[k].line != t[at].line)
                break;
            if (t[k].kind == Token::Word && isKeyword(block, t[k].text)) break;
            span.push_back(k);
        }
        const bool numeric = std::all_of(v.begin(), v.end(), isNumber);
        const bool wordy = std::none_of(v.begin(), v.end(), isNumber);
        std::vector<std::size_t> numbers, others;
        for (std::size_t k : span)
            (t[k].kind == Token::Word && isNumber(t[k].text) ? numbers : others).push_back(k);
        std::vector<std::size_t> replace = span;
        if (numeric && numbers.size() == v.size() && numbers.size() != span.size())
            replace = numbers;
        if (wordy && others.size() == v.size() && others.size() != span.size()) replace = others;
        if (replace.empty()) {
            // A flag (`inside`, `obj`): its value is its presence.
            throw pathError(path, "'" + key + "' is a flag without a value; it cannot be swept");
        }
        const bool quoted = t[replace.front()].kind == Token::String;
        // Replace the chosen tokens: the first gets the whole value when they are contiguous
        // with it, else value words go one by one.
        std::size_t pos = 0;
        if (replace.size() == v.size()) {
            for (std::size_t k = 0; k < replace.size(); ++k) {
                const Token& tok = t[replace[k]];
                out += text.substr(pos, tok.begin - pos) + spelled(v[k], quoted);
                pos = tok.end;
            }
        } else {
            out += text.substr(0, t[replace.front()].begin) + spelled(value, quoted);
            pos = t[replace.back()].end;
        }
        out += text.substr(pos);
    }
    try {
        return writeScene(parseSceneString(out, filename));
    } catch (const InputError& e) {
        // The parser's own words, the variant's text left out: it is not a file the user has.
        std::string msg;
        for (const Diagnostic& d : e.diagnostics()) msg += (msg.empty() ? "" : "; ") + d.message;
        throw pathError(path, "the value '" + value + "' is refused: " + msg);
    }
}

std::vector<SweepVariant> expandSweep(const std::string& text, const std::string& filename,
                                      const std::vector<SweepSetting>& settings) {
    std::size_t total = 1;
    for (const SweepSetting& s : settings) {
        if (s.values.empty()) throw InputError("--set " + s.path + ": no values");
        total *= s.values.size();
        if (total > 9999) throw InputError("the sweep has more than 9999 variants; split it");
    }
    // Each value checked once on the base scene, so a bad one is named before any work.
    for (const SweepSetting& s : settings)
        for (const std::string& v : s.values) setSceneValue(text, filename, s.path, v);
    std::vector<SweepVariant> out;
    out.reserve(total);
    for (std::size_t n = 0; n < total; ++n) {
        SweepVariant var;
        var.index = int(n) + 1;
        std::string scene = text;
        std::size_t rest = n, stride = total;
        for (const SweepSetting& s : settings) {
            stride /= s.values.size();
            const std::string& v = s.values[rest / stride];
            rest %= stride;
            scene = setSceneValue(scene, filename, s.path, v);
            var.parameters.emplace_back(s.path, v);
        }
        var.text = std::move(scene);
        out.push_back(std::move(var));
    }
    return out;
}

}  // namespace tomato::app
