#pragma once
// A strict checker of RenderMan RIB text, for the tests of the RIB export
// (io/rib_writer.h): stricter than a renderer, which often warns and goes on, so that
// a file it accepts renders the same in every RenderMan-compatible renderer. It checks
//   - tokens: numbers, "strings", [arrays] (not nested), request names, # comments;
//   - request names against the requests it knows, and each request's positional
//     arguments (count and type);
//   - parameter lists: "name" value pairs, names declared (the standard declarations or
//     an inline "class type name"), value types, and lengths against the primitive's
//     sizes (P = 3 floats per vertex, N the same, st = 2 per vertex; uniform ones per face);
//   - PointsPolygons and PointsGeneralPolygons: nverts, nloops and vertices consistent,
//     every index inside P;
//   - blocks: FrameBegin/End, WorldBegin/End, AttributeBegin/End, TransformBegin/End
//     balanced and properly nested; options before WorldBegin, geometry inside it.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace rib {

struct Token {
    enum Kind { Name, Number, String, Array } kind = Name;
    std::string text;                  // Name, String
    double number = 0;                 // Number
    std::vector<double> numbers;       // Array of numbers
    std::vector<std::string> strings;  // Array of strings
    bool string_array = false;
    int line = 0;
    std::size_t size() const { return string_array ? strings.size() : numbers.size(); }
};

struct Report {
    std::vector<std::string> errors;      // "line N: ..."
    std::map<std::string, int> requests;  // how often each request appears
    std::vector<std::string> displays;    // Display file names
    int width = 0, height = 0;            // Format
    bool ok() const { return errors.empty(); }
    int count(const std::string& request) const {
        auto it = requests.find(request);
        return it == requests.end() ? 0 : it->second;
    }
    std::string str() const {
        std::string s;
        for (const auto& e : errors) s += e + "\n";
        return s;
    }
};

namespace detail {

enum Arg { Num, Str, NumArr, StrArr, NumOrStr };

struct RequestSpec {
    std::vector<Arg> args;
    int array_len = -1;  // for a single NumArr argument: its required length (-1: any)
    bool params = false;
    enum Where { Anywhere, Options, World } where = Anywhere;
    bool geometry = false;
};

inline const std::map<std::string, RequestSpec>& requests() {
    using W = RequestSpec::Where;
    static const std::map<std::string, RequestSpec> r = {
        {"version", {{Num}, -1, false, W::Options}},
        {"FrameBegin", {{Num}, -1, false, W::Options}},
        {"FrameEnd", {{}, -1, false, W::Options}},
        {"WorldBegin", {{}, -1, false, W::Options}},
        {"WorldEnd", {{}, -1, false, W::World}},
        {"AttributeBegin", {}},
        {"AttributeEnd", {}},
        {"TransformBegin", {}},
        {"TransformEnd", {}},
        {"Display", {{Str, Str, Str}, -1, true, W::Options}},
        {"Format", {{Num, Num, Num}, -1, false, W::Options}},
        {"PixelSamples", {{Num, Num}, -1, false, W::Options}},
        {"ShadingRate", {{Num}}},
        {"Projection", {{Str}, -1, true, W::Options}},
        {"Clipping", {{Num, Num}, -1, false, W::Options}},
        {"Option", {{Str}, -1, true, W::Options}},
        {"Hider", {{Str}, -1, true, W::Options}},
        {"Declare", {{Str, Str}}},
        {"Identity", {}},
        {"Scale", {{Num, Num, Num}}},
        {"Translate", {{Num, Num, Num}}},
        {"Rotate", {{Num, Num, Num, Num}}},
        {"ConcatTransform", {{NumArr}, 16}},
        {"Transform", {{NumArr}, 16}},
        {"LightSource", {{Str, NumOrStr}, -1, true, W::World}},
        {"Illuminate", {{NumOrStr, Num}, -1, false, W::World}},
        {"Surface", {{Str}, -1, true}},
        {"Attribute", {{Str}, -1, true}},
        {"Color", {{NumArr}, 3}},
        {"Opacity", {{NumArr}, 3}},
        {"Sides", {{Num}}},
        {"PointsPolygons", {{NumArr, NumArr}, -1, true, W::World, true}},
        {"PointsGeneralPolygons", {{NumArr, NumArr, NumArr}, -1, true, W::World, true}},
        {"Points", {{}, -1, true, W::World, true}},
        {"Polygon", {{}, -1, true, W::World, true}},
        {"Sphere", {{Num, Num, Num, Num}, -1, true, W::World, true}},
    };
    return r;
}

// Declared parameter types: class and type of the standard names and of those the
// standard shaders take.
struct Decl {
    std::string cls;   // constant, uniform, varying, vertex, facevarying
    std::string type;  // float, point, normal, vector, color, string, matrix, integer
    int array = 1;     // float[n]
    int size() const {
        int base = 1;
        if (type == "point" || type == "normal" || type == "vector" || type == "color") base = 3;
        if (type == "matrix") base = 16;
        return base * array;
    }
    bool isString() const { return type == "string"; }
};

inline const std::map<std::string, Decl>& standardDecls() {
    static const std::map<std::string, Decl> d = {
        {"P", {"vertex", "point"}},
        {"N", {"varying", "normal"}},
        {"Cs", {"varying", "color"}},
        {"Os", {"varying", "color"}},
        {"st", {"varying", "float", 2}},
        {"s", {"varying", "float"}},
        {"t", {"varying", "float"}},
        {"width", {"varying", "float"}},
        {"constantwidth", {"constant", "float"}},
        {"fov", {"uniform", "float"}},
        {"intensity", {"uniform", "float"}},
        {"lightcolor", {"uniform", "color"}},
        {"from", {"uniform", "point"}},
        {"to", {"uniform", "point"}},
        {"Ka", {"uniform", "float"}},
        {"Kd", {"uniform", "float"}},
        {"Ks", {"uniform", "float"}},
        {"roughness", {"uniform", "float"}},
        {"specularcolor", {"uniform", "color"}},
        {"coneangle", {"uniform", "float"}},
        {"conedeltaangle", {"uniform", "float"}},
        {"beamdistribution", {"uniform", "float"}},
    };
    return d;
}

// "vertex point P", "uniform float[2] st", or a standard name.
inline std::optional<std::pair<std::string, Decl>> declaration(const std::string& text) {
    std::istringstream in(text);
    std::vector<std::string> w;
    for (std::string s; in >> s;) w.push_back(s);
    if (w.size() == 1) {
        auto it = standardDecls().find(w[0]);
        if (it == standardDecls().end()) return std::nullopt;
        return std::make_pair(w[0], it->second);
    }
    if (w.size() != 3) return std::nullopt;
    static const std::vector<std::string> classes = {"constant", "uniform", "varying", "vertex",
                                                     "facevarying"};
    static const std::vector<std::string> types = {"float", "point",  "normal", "vector",
                                                   "color", "string", "matrix", "integer"};
    Decl d;
    d.cls = w[0];
    std::string type = w[1];
    if (auto b = type.find('['); b != std::string::npos) {
        if (type.back() != ']') return std::nullopt;
        d.array = std::atoi(type.substr(b + 1).c_str());
        if (d.array < 1) return std::nullopt;
        type = type.substr(0, b);
    }
    d.type = type;
    if (std::find(classes.begin(), classes.end(), d.cls) == classes.end()) return std::nullopt;
    if (std::find(types.begin(), types.end(), d.type) == types.end()) return std::nullopt;
    return std::make_pair(w[2], d);
}

class Lexer {
  public:
    Lexer(const std::string& text, Report& report) : s_(text), r_(report) {}

    std::vector<Token> all() {
        std::vector<Token> out;
        while (true) {
            skip();
            if (i_ >= s_.size()) break;
            const char c = s_[i_];
            if (c == '[') {
                out.push_back(array());
            } else if (c == ']') {
                error("']' without '['");
                ++i_;
            } else if (c == '"') {
                Token t;
                t.kind = Token::String;
                t.line = line_;
                if (!string(t.text)) break;
                out.push_back(t);
            } else if (startsNumber(c)) {
                Token t;
                t.kind = Token::Number;
                t.line = line_;
                if (!number(t.number)) break;
                out.push_back(t);
            } else if (std::isalpha(static_cast<unsigned char>(c))) {
                Token t;
                t.kind = Token::Name;
                t.line = line_;
                while (i_ < s_.size() &&
                       (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_'))
                    t.text += s_[i_++];
                out.push_back(t);
            } else {
                error(std::string("unexpected character '") + c + "'");
                ++i_;
            }
        }
        return out;
    }

  private:
    void error(const std::string& m) {
        r_.errors.push_back("line " + std::to_string(line_) + ": " + m);
    }
    static bool startsNumber(char c) {
        return std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.';
    }

    void skip() {
        while (i_ < s_.size()) {
            const char c = s_[i_];
            if (c == '\n') {
                ++line_;
                ++i_;
            } else if (std::isspace(static_cast<unsigned char>(c))) {
                ++i_;
            } else if (c == '#') {
                while (i_ < s_.size() && s_[i_] != '\n') ++i_;
            } else {
                break;
            }
        }
    }

    bool string(std::string& out) {
        ++i_;  // opening quote
        while (i_ < s_.size() && s_[i_] != '"') {
            if (s_[i_] == '\n') {
                error("unterminated string");
                return false;
            }
            if (s_[i_] == '\\' && i_ + 1 < s_.size()) ++i_;
            out += s_[i_++];
        }
        if (i_ >= s_.size()) {
            error("unterminated string");
            return false;
        }
        ++i_;
        return true;
    }

    // Digits, one optional point and exponent: what RIB numbers are (no nan, no inf).
    bool number(double& v) {
        const std::size_t start = i_;
        if (s_[i_] == '-' || s_[i_] == '+') ++i_;
        bool digits = false;
        while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_])))
            ++i_, digits = true;
        if (i_ < s_.size() && s_[i_] == '.') {
            ++i_;
            while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_])))
                ++i_, digits = true;
        }
        if (digits && i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) {
            ++i_;
            if (i_ < s_.size() && (s_[i_] == '-' || s_[i_] == '+')) ++i_;
            bool exp = false;
            while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_])))
                ++i_, exp = true;
            if (!exp) digits = false;
        }
        const bool ends = i_ >= s_.size() || std::isspace(static_cast<unsigned char>(s_[i_])) ||
                          s_[i_] == ']' || s_[i_] == '[' || s_[i_] == '"' || s_[i_] == '#';
        if (!digits || !ends) {
            std::size_t e = i_;
            while (e < s_.size() && !std::isspace(static_cast<unsigned char>(s_[e])) &&
                   s_[e] != ']')
                ++e;
            error("malformed number '" + s_.substr(start, e - start) + "'");
            i_ = e;
            return false;
        }
        v = std::strtod(s_.substr(start, i_ - start).c_str(), nullptr);
        if (!std::isfinite(v)) {
            error("number out of range '" + s_.substr(start, i_ - start) + "'");
            return false;
        }
        return true;
    }

    Token array() {
        Token t;
        t.kind = Token::Array;
        t.line = line_;
        ++i_;
        bool nums = false, strs = false;
        while (true) {
            skip();
            if (i_ >= s_.size()) {
                error("unterminated array");
                return t;
            }
            const char c = s_[i_];
            if (c == ']') {
                ++i_;
                break;
            }
            if (c == '"') {
                std::string v;
                if (!string(v)) return t;
                t.strings.push_back(v);
                strs = true;
            } else if (startsNumber(c)) {
                double v;
                if (!number(v)) continue;
                t.numbers.push_back(v);
                nums = true;
            } else if (c == '[') {
                error("nested array");
                ++i_;
            } else {
                error(std::string("unexpected '") + c + "' in an array");
                ++i_;
            }
        }
        if (nums && strs) error("array mixes numbers and strings");
        t.string_array = strs;
        return t;
    }

    const std::string& s_;
    Report& r_;
    std::size_t i_ = 0;
    int line_ = 1;
};

inline bool isInteger(double v) { return std::floor(v) == v; }

}  // namespace detail

inline Report check(const std::string& text) {
    using namespace detail;
    Report r;
    std::vector<Token> tokens = Lexer(text, r).all();
    auto err = [&](int line, const std::string& m) {
        r.errors.push_back("line " + std::to_string(line) + ": " + m);
    };

    std::vector<std::string> blocks;  // open Frame, World, Attribute, Transform
    bool in_world = false;
    int worlds = 0;
    std::size_t i = 0;
    while (i < tokens.size()) {
        const Token& req = tokens[i++];
        if (req.kind != Token::Name) {
            err(req.line, "expected a request name, got a " +
                              std::string(req.kind == Token::String   ? "string"
                                          : req.kind == Token::Number ? "number"
                                                                      : "array"));
            continue;
        }
        const auto spec_it = requests().find(req.text);
        if (spec_it == requests().end()) {
            err(req.line, "unknown request '" + req.text + "'");
            while (i < tokens.size() && tokens[i].kind != Token::Name) ++i;
            continue;
        }
        const RequestSpec& spec = spec_it->second;
        const std::string& name = req.text;
        ++r.requests[name];

        // Positional arguments: everything up to the next name, or the first string of
        // a parameter list.
        std::vector<const Token*> args;
        while (i < tokens.size() && tokens[i].kind != Token::Name &&
               args.size() < spec.args.size()) {
            // Color and Opacity also take their three numbers bare.
            if ((name == "Color" || name == "Opacity") && tokens[i].kind == Token::Number) break;
            args.push_back(&tokens[i++]);
        }
        if (name == "Color" || name == "Opacity") {
            if (args.empty()) {
                std::vector<double> bare;
                while (i < tokens.size() && tokens[i].kind == Token::Number)
                    bare.push_back(tokens[i++].number);
                if (bare.size() != 3)
                    err(req.line, name + " takes 3 numbers, got " + std::to_string(bare.size()));
                continue;
            }
        }
        if (args.size() != spec.args.size()) {
            err(req.line, name + " takes " + std::to_string(spec.args.size()) +
                              " argument(s), got " + std::to_string(args.size()));
        }
        bool args_ok = args.size() == spec.args.size();
        for (std::size_t a = 0; a < args.size(); ++a) {
            const Token& t = *args[a];
            bool ok = false;
            switch (spec.args[a]) {
                case Num:
                    ok = t.kind == Token::Number;
                    break;
                case Str:
                    ok = t.kind == Token::String;
                    break;
                case NumOrStr:
                    ok = t.kind == Token::Number || t.kind == Token::String;
                    break;
                case NumArr:
                    ok = t.kind == Token::Array && !t.string_array;
                    break;
                case StrArr:
                    ok = t.kind == Token::Array && (t.string_array || t.size() == 0);
                    break;
            }
            if (!ok) {
                err(t.line, name + ": argument " + std::to_string(a + 1) + " has the wrong type");
                args_ok = false;
            } else if (spec.args[a] == NumArr && spec.array_len >= 0 &&
                       static_cast<int>(t.size()) != spec.array_len) {
                err(t.line, name + " takes an array of " + std::to_string(spec.array_len) +
                                " numbers, got " + std::to_string(t.size()));
                args_ok = false;
            }
        }

        // Parameter list.
        struct Param {
            std::string name;
            Decl decl;
            const Token* value;
        };
        std::vector<Param> params;
        while (i < tokens.size() && tokens[i].kind != Token::Name) {
            const Token& key = tokens[i++];
            if (!spec.params) {
                err(key.line, name + " takes no parameter list");
                continue;
            }
            if (key.kind != Token::String) {
                err(key.line, name + ": a parameter name must be a string");
                continue;
            }
            if (i >= tokens.size() || tokens[i].kind == Token::Name) {
                err(key.line, name + ": parameter \"" + key.text + "\" has no value");
                continue;
            }
            const Token& value = tokens[i++];
            // Display's and the shaders' own parameters are not declared globally;
            // only the geometry's and the standard ones are checked by type.
            auto d = declaration(key.text);
            if (!d) {
                if (spec.geometry)
                    err(key.line, name + ": undeclared parameter \"" + key.text + "\"");
                else if (name != "Display" && name != "Option" && name != "Attribute" &&
                         name != "Hider" && name != "Surface" && name != "LightSource" &&
                         name != "Projection")
                    err(key.line, name + ": undeclared parameter \"" + key.text + "\"");
                continue;
            }
            const bool is_string =
                value.kind == Token::String || (value.kind == Token::Array && value.string_array);
            if (is_string != d->second.isString()) {
                err(value.line, name + ": parameter \"" + key.text + "\" has the wrong type");
                continue;
            }
            params.push_back({d->first, d->second, &value});
        }
        auto count = [](const Param& p) {
            return p.value->kind == Token::Array ? p.value->size() : std::size_t(1);
        };
        auto find = [&](const std::string& n) -> const Param* {
            for (const Param& p : params)
                if (p.name == n) return &p;
            return nullptr;
        };

        // Where the request may appear, and the blocks.
        if (spec.where == RequestSpec::Options && in_world)
            err(req.line, name + " inside WorldBegin/WorldEnd");
        if (spec.where == RequestSpec::World && !in_world && name != "WorldEnd")
            err(req.line, name + " outside WorldBegin/WorldEnd");
        auto open = [&](const std::string& b) { blocks.push_back(b); };
        auto close = [&](const std::string& b) {
            if (blocks.empty() || blocks.back() != b)
                err(req.line, b + "End without a matching " + b + "Begin" +
                                  (blocks.empty() ? "" : " (open: " + blocks.back() + "Begin)"));
            else
                blocks.pop_back();
        };
        if (name == "FrameBegin") {
            if (std::find(blocks.begin(), blocks.end(), "Frame") != blocks.end())
                err(req.line, "nested FrameBegin");
            open("Frame");
        } else if (name == "FrameEnd") {
            close("Frame");
        } else if (name == "WorldBegin") {
            open("World");
            in_world = true;
            ++worlds;
        } else if (name == "WorldEnd") {
            if (!in_world) err(req.line, "WorldEnd without a matching WorldBegin");
            close("World");
            in_world = false;
        } else if (name == "AttributeBegin") {
            open("Attribute");
        } else if (name == "AttributeEnd") {
            close("Attribute");
        } else if (name == "TransformBegin") {
            open("Transform");
        } else if (name == "TransformEnd") {
            close("Transform");
        }

        if (name == "Display" && args_ok) r.displays.push_back(args[0]->text);
        if (name == "Format" && args_ok) {
            for (const Token* t : args)
                if (!isInteger(t->number) || (t != args[2] && t->number < 1))
                    err(req.line, "Format: width and height must be whole numbers >= 1");
            r.width = static_cast<int>(args[0]->number);
            r.height = static_cast<int>(args[1]->number);
        }

        // Sizes of the primitive, then of every parameter against them.
        if (!spec.geometry) {
            for (const Param& p : params)
                if (count(p) != static_cast<std::size_t>(p.decl.size()))
                    err(req.line, name + ": parameter \"" + p.name + "\" needs " +
                                      std::to_string(p.decl.size()) + " value(s), got " +
                                      std::to_string(count(p)));
            continue;
        }
        const Param* P = find("P");
        if (name != "Sphere" && !P) {
            err(req.line, name + " without \"P\"");
            continue;
        }
        std::size_t vertices = 0, faces = 1, corners = 0;
        if (P) {
            if (count(*P) % 3 != 0 || count(*P) == 0) {
                err(req.line,
                    name + ": \"P\" needs 3 floats per vertex, got " + std::to_string(count(*P)));
                continue;
            }
            vertices = count(*P) / 3;
        }
        if ((name == "PointsPolygons" || name == "PointsGeneralPolygons") && args_ok) {
            const bool general = name == "PointsGeneralPolygons";
            const std::vector<double>& nverts = args[general ? 1 : 0]->numbers;
            const std::vector<double>& verts = args[general ? 2 : 1]->numbers;
            bool ok = true;
            if (general) {
                const std::vector<double>& nloops = args[0]->numbers;
                double loops = 0;
                for (double n : nloops) {
                    if (!isInteger(n) || n < 1) ok = false;
                    loops += n;
                }
                if (!ok) err(req.line, name + ": nloops must be whole numbers >= 1");
                if (loops != nverts.size()) {
                    err(req.line, name + ": nloops add up to " +
                                      std::to_string(static_cast<long>(loops)) +
                                      " loops but nverts has " + std::to_string(nverts.size()));
                    ok = false;
                }
                faces = nloops.size();
            } else {
                faces = nverts.size();
            }
            double total = 0;
            for (double n : nverts) {
                if (!isInteger(n) || n < 3) {
                    err(req.line, name + ": every polygon needs a whole number >= 3 of vertices");
                    ok = false;
                    break;
                }
                total += n;
            }
            if (ok && total != verts.size()) {
                err(req.line, name + ": nverts add up to " +
                                  std::to_string(static_cast<long>(total)) + " but vertices has " +
                                  std::to_string(verts.size()));
                ok = false;
            }
            double largest = -1;
            for (double v : verts) {
                if (!isInteger(v) || v < 0) {
                    err(req.line, name + ": vertex indices must be whole numbers >= 0");
                    ok = false;
                    break;
                }
                largest = std::max(largest, v);
            }
            if (ok && largest + 1 != static_cast<double>(vertices)) {
                err(req.line, name + ": the vertices use " +
                                  std::to_string(static_cast<long>(largest + 1)) +
                                  " points but \"P\" holds " + std::to_string(vertices));
            }
            corners = verts.size();
            if (faces == 0) err(req.line, name + " with no polygon");
        } else if (name == "Points" || name == "Polygon") {
            corners = vertices;
        }
        for (const Param& p : params) {
            std::size_t n = 1;
            const std::string& cls = p.decl.cls;
            if (cls == "vertex" || cls == "varying")
                n = vertices;
            else if (cls == "uniform")
                n = faces;
            else if (cls == "facevarying")
                n = corners;
            const std::size_t want = n * p.decl.size();
            if (count(p) != want)
                err(req.line,
                    name + ": \"" + p.name + "\" needs " + std::to_string(want) + " values (" +
                        cls + " " + p.decl.type +
                        (p.decl.array > 1 ? "[" + std::to_string(p.decl.array) + "]" : "") +
                        "), got " + std::to_string(count(p)));
        }
    }
    for (auto b = blocks.rbegin(); b != blocks.rend(); ++b)
        r.errors.push_back("end of file: " + *b + "Begin without " + *b + "End");
    if (worlds == 0) r.errors.push_back("end of file: no WorldBegin");
    return r;
}

}  // namespace rib
