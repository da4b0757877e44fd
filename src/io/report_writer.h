#pragma once
// report.json: the machine-readable account of a run (format: docs/user-guide.md,
// `tomato run`). Non-finite numbers are written as null, never as NaN.
#include <nlohmann/json.hpp>
#include <string>

#include "scene/run_report.h"

namespace tomato::io {

nlohmann::json toJson(const RunReport& report);
void writeReport(const std::string& path, const RunReport& report);

}  // namespace tomato::io
