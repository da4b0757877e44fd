#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "app/commands.h"
#include "contact/ccd.h"
#include "core/error.h"

namespace tomato::app {

namespace {

// One query line: the point and the triangle's corners at the start, then at the end.
contact::VertexFaceMotion motionFrom(const Real x[24]) {
    auto at = [x](int k) { return Vec3(x[3 * k], x[3 * k + 1], x[3 * k + 2]); };
    return {at(0), at(1), at(2), at(3), at(4), at(5), at(6), at(7)};
}

Diagnostic lineError(const std::string& path, int line, int column, std::string message) {
    Diagnostic d;
    d.where.file = path;
    d.where.line = line;
    d.where.column = column;
    d.message = std::move(message);
    return d;
}

// Reads every query of the file, or throws InputError naming each bad line (file:line:col).
std::vector<contact::VertexFaceMotion> readQueries(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw InputError(path + ": cannot open the query file");
    std::vector<contact::VertexFaceMotion> queries;
    std::vector<Diagnostic> errors;
    std::string line;
    for (int line_no = 1; std::getline(in, line); ++line_no) {
        Real x[24];
        int count = 0;
        bool bad = false;
        std::size_t i = 0;
        const std::size_t n = line.size();
        while (i < n && !bad) {
            while (i < n &&
                   (line[i] == ' ' || line[i] == '\t' || line[i] == '\r' || line[i] == ','))
                ++i;
            if (i >= n) break;
            if (line[i] == '#') break;  // the rest of the line is a comment
            std::size_t j = i;
            while (j < n && line[j] != ' ' && line[j] != '\t' && line[j] != '\r' && line[j] != ',')
                ++j;
            Real value = 0;
            const char* first = line.data() + i + (line[i] == '+' ? 1 : 0);
            const auto [end, ec] = std::from_chars(first, line.data() + j, value);
            if (ec != std::errc() || end != line.data() + j || !std::isfinite(value)) {
                errors.push_back(lineError(path, line_no, static_cast<int>(i) + 1,
                                           "not a finite number: '" + line.substr(i, j - i) + "'"));
                bad = true;
            } else if (count < 24) {
                x[count++] = value;
            } else {
                ++count;
            }
            i = j;
        }
        if (bad || count == 0) continue;  // blank and comment lines are allowed
        if (count != 24) {
            errors.push_back(lineError(path, line_no, 1,
                                       "expected 24 numbers (point and triangle at the start, "
                                       "then at the end), got " +
                                           std::to_string(count)));
            continue;
        }
        queries.push_back(motionFrom(x));
    }
    if (!errors.empty()) throw InputError(std::move(errors));
    return queries;
}

}  // namespace

int ccdCommand(const CcdOptions& options, std::ostream& out, std::ostream& err) {
    std::vector<contact::VertexFaceMotion> queries;
    try {
        queries = readQueries(options.file);
    } catch (const InputError& e) {
        err << e.what() << '\n';
        return kBadInput;
    }
    contact::CcdSettings settings;
    settings.eps = options.eps;
    std::vector<contact::VertexFaceHit> hits(queries.size());
    std::vector<char> hit(queries.size(), 0);
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k < queries.size(); ++k)
        hit[k] = contact::vertexFaceCcd(queries[k], settings, &hits[k]) ? 1 : 0;
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    long n_hits = 0;
    for (char h : hit) n_hits += h;
    if (options.json) {
        // In this order: queries, hits, seconds.
        nlohmann::ordered_json summary;
        summary["queries"] = queries.size();
        summary["hits"] = n_hits;
        summary["seconds"] = seconds;
        out << summary.dump() << '\n';
        return kOk;
    }
    char buf[64];
    for (std::size_t k = 0; k < queries.size(); ++k) {
        if (hit[k]) {
            std::snprintf(buf, sizeof buf, "1 %.17g\n", hits[k].t);
            out << buf;
        } else {
            out << "0\n";
        }
    }
    return kOk;
}

}  // namespace tomato::app
