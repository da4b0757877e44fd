#include "core/timer.h"

namespace tomato {

std::size_t StageTimes::slot(const std::string& name) {
    for (std::size_t i = 0; i < entries_.size(); ++i)
        if (entries_[i].name == name) return i;
    entries_.push_back({name, 0.0});
    return entries_.size() - 1;
}

bool StageTimes::has(const std::string& name) const {
    for (const auto& e : entries_)
        if (e.name == name) return true;
    return false;
}

}  // namespace tomato
