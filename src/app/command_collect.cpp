// `tomato sweep collect DIR` (app/sweep_command.h): every run's report.json merged into
// DIR/results.csv and DIR/results.json, one row per variant of DIR/sweep.json.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "app/child_process.h"
#include "app/commands.h"
#include "app/sweep_command.h"
#include "io/atomic_file.h"

namespace tomato::app {

namespace fs = std::filesystem;

namespace {

std::string readFile(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The last line of a task's log that says what went wrong, shortened.
std::string lastLogLine(const fs::path& log) {
    std::istringstream in(readFile(log));
    std::string line, last;
    while (std::getline(in, line))
        if (!line.empty()) last = line;
    if (last.size() > 300) last = last.substr(0, 300) + "...";
    return last;
}

std::string csvField(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string out = "\"";
    for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
    return out + "\"";
}

std::string csvNumber(const nlohmann::json& v) {
    if (v.is_null()) return "";
    if (v.is_number_integer()) return std::to_string(v.get<long long>());
    std::ostringstream s;
    s << std::setprecision(17) << v.get<double>();
    return s.str();
}

}  // namespace

int collectCommand(const CollectOptions& o, std::ostream& out, std::ostream& err) {
    const fs::path dir(o.dir);
    nlohmann::json manifest;
    try {
        manifest = nlohmann::json::parse(readFile(dir / "sweep.json"));
        if (!manifest.contains("variants") || !manifest["variants"].is_array())
            throw std::runtime_error("no variants array");
    } catch (const std::exception& e) {
        err << "error: " << (dir / "sweep.json").string() << " is missing or not a sweep manifest ("
            << e.what() << "); give the --out folder of `tomato sweep`\n";
        return kBadInput;
    }
    if (o.plot.size() != 0 && o.plot.size() != 2) {
        err << "error: --plot takes two columns, X and Y\n";
        return kBadInput;
    }
    std::vector<std::string> params;
    for (const auto& p : manifest["parameters"]) params.push_back(p.get<std::string>());

    nlohmann::json rows = nlohmann::json::array();
    std::vector<std::string> missing, failed;
    for (const auto& v : manifest["variants"]) {
        const std::string id = v["id"].get<std::string>();
        const fs::path run = dir / v["run"].get<std::string>();
        nlohmann::json row;
        row["id"] = id;
        row["parameters"] = v["parameters"];
        row["wall_seconds"] = nullptr, row["steps"] = nullptr, row["final_energy"] = nullptr;
        row["max_error_estimate"] = nullptr, row["leaks"] = nullptr;
        row["reason"] = "";
        std::error_code ec;
        nlohmann::json report;
        bool have_report = false;
        if (fs::exists(run / "report.json", ec)) {
            try {
                report = nlohmann::json::parse(readFile(run / "report.json"));
                have_report = true;
            } catch (const std::exception&) {
                row["status"] = "failed";
                row["reason"] = "report.json is not valid JSON";
            }
        }
        if (have_report) {
            row["status"] = report.value("status", "error");
            row["wall_seconds"] = report.value("wall_seconds", nlohmann::json());
            row["steps"] = report.value("steps", nlohmann::json());
            const auto& frames = report.value("frames", nlohmann::json::array());
            if (!frames.empty()) {
                const auto& last = frames.back();
                const auto ke = last.value("kinetic_energy", nlohmann::json());
                const auto pe = last.value("potential_energy", nlohmann::json());
                if (ke.is_number() && pe.is_number())
                    row["final_energy"] = ke.get<double>() + pe.get<double>();
            }
            double max_err = -1;
            long long leaks = 0;
            bool leaks_reported = false;
            for (const auto& f : frames) {
                if (f.contains("error_estimate") && f["error_estimate"].is_number())
                    max_err = std::max(max_err, f["error_estimate"].get<double>());
                // Written per frame by the contact stage; absent without one.
                if (f.contains("leaks") && f["leaks"].is_number()) {
                    leaks += f["leaks"].get<long long>();
                    leaks_reported = true;
                }
            }
            if (max_err >= 0) row["max_error_estimate"] = max_err;
            if (leaks_reported) row["leaks"] = leaks;
            if (row["status"] != "ok") row["reason"] = report.value("message", "");
        } else if (!row.contains("status")) {
            const std::string log =
                fs::exists(run / "log.txt", ec) ? lastLogLine(run / "log.txt") : "";
            if (fs::exists(run / "checkpoint.bin", ec)) {
                row["status"] = "missing";
                row["reason"] =
                    "no report.json yet; checkpoint.bin present (still running, or "
                    "interrupted: resume it)";
            } else if (log.find("error") != std::string::npos ||
                       log.find("unstable") != std::string::npos) {
                row["status"] = "failed";
                row["reason"] = log;
            } else {
                row["status"] = "missing";
                row["reason"] = "no report.json (not run yet, or still running)";
            }
        }
        const std::string status = row["status"];
        if (status == "missing")
            missing.push_back(id);
        else if (status != "ok")
            failed.push_back(id);
        rows.push_back(row);
    }

    // results.csv: id, the parameters, then the measurements.
    std::ostringstream csv;
    csv << "id";
    for (const std::string& p : params) csv << "," << csvField(p);
    csv << ",status,wall_seconds,steps,final_energy,max_error_estimate,leaks,reason\n";
    for (const auto& r : rows) {
        csv << r["id"].get<std::string>();
        for (const std::string& p : params)
            csv << "," << csvField(r["parameters"].value(p, std::string()));
        csv << "," << r["status"].get<std::string>() << "," << csvNumber(r["wall_seconds"]) << ","
            << csvNumber(r["steps"]) << "," << csvNumber(r["final_energy"]) << ","
            << csvNumber(r["max_error_estimate"]) << "," << csvNumber(r["leaks"]) << ","
            << csvField(r["reason"].get<std::string>()) << "\n";
    }
    nlohmann::json results;
    results["sweep"] = fs::absolute(dir).string();
    results["parameters"] = params;
    results["rows"] = rows;
    results["complete"] = int(rows.size() - missing.size() - failed.size());
    results["missing"] = missing;
    results["failed"] = failed;
    try {
        io::writeFileAtomically((dir / "results.csv").string(),
                                [&](std::ostream& f) { f << csv.str(); });
        io::writeFileAtomically((dir / "results.json").string(),
                                [&](std::ostream& f) { f << results.dump(2) << "\n"; });
    } catch (const std::exception& e) {
        err << "error: cannot write the results: " << e.what() << '\n';
        return kFailure;
    }
    out << "collect: " << rows.size() << " variant(s): " << results["complete"].get<int>()
        << " ok, " << failed.size() << " failed, " << missing.size() << " missing -> "
        << (dir / "results.csv").string() << '\n';
    for (const auto& r : rows)
        if (r["status"] != "ok")
            out << "  " << r["id"].get<std::string>() << " " << r["status"].get<std::string>()
                << ": " << r["reason"].get<std::string>() << '\n';

    if (o.plot.size() == 2) {
        auto safe = [](std::string s) {
            for (char& c : s)
                if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
            return s;
        };
        const fs::path png = dir / ("plot_" + safe(o.plot[1]) + "_vs_" + safe(o.plot[0]) + ".png");
        const std::string script = std::string(TOMATO_SCRIPT_DIR) + "/plot_sweep.py";
        const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
        const int rc = runProgram(
            {python, script, (dir / "results.json").string(), o.plot[0], o.plot[1], png.string()});
        if (rc != 0) {
            err << "error: plotting failed (status " << rc
                << "); is python3-matplotlib installed, and are " << o.plot[0] << " and "
                << o.plot[1] << " columns of results.csv?\n";
            return rc == 2 ? kBadInput : kFailure;
        }
        out << "collect: plot -> " << png.string() << '\n';
    }
    return kOk;
}

}  // namespace tomato::app
