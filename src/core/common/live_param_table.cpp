#include "aerial_phri/common/live_param_table.h"

#include <cmath>
#include <sstream>
#include <vector>

namespace aerial_phri {

namespace {

std::vector<std::string> axesOf(const LiveParamRow& row) {
  std::vector<std::string> out;
  std::istringstream is(row.axes);
  std::string a;
  while (is >> a) out.push_back(a);
  return out;
}

}  // namespace

const LiveParamRow* findLiveParamRow(const std::string& group, const std::string& key, int index) {
  const LiveParamRow* rows = liveParamRows();
  for (std::size_t i = 0; i < liveParamRowCount(); ++i) {
    const LiveParamRow& r = rows[i];
    if (group == r.group && key == r.key && index >= r.first && index < r.first + r.count) return &r;
  }
  return nullptr;
}

const LiveParamRow* findLiveParamRowByName(const std::string& group, const std::string& name, int* index) {
  const LiveParamRow* rows = liveParamRows();
  for (std::size_t i = 0; i < liveParamRowCount(); ++i) {
    const LiveParamRow& r = rows[i];
    if (group != r.group) continue;
    for (int j = r.first; j < r.first + r.count; ++j) {
      if (liveParamName(r, j) == name) {
        if (index) *index = j;
        return &r;
      }
    }
  }
  return nullptr;
}

std::string liveParamName(const LiveParamRow& row, int index) {
  const std::vector<std::string> axes = axesOf(row);
  if (axes.empty()) return row.name;
  return std::string(row.name) + "_" + (index >= 0 && index < static_cast<int>(axes.size()) ? axes[index] : "?");
}

bool liveParamInRange(const LiveParamRow& row, double v) {
  if (!std::isfinite(v)) return false;
  const bool lo_ok = row.lo_open ? v > row.lo : v >= row.lo;
  const bool hi_ok = std::isinf(row.hi) ? true : (row.hi_open ? v < row.hi : v <= row.hi);
  return lo_ok && hi_ok;
}

std::string checkLiveParam(const LiveParamRow& row, const std::string& prefix, int index, double v) {
  if (liveParamInRange(row, v)) return "";
  std::ostringstream os;
  os << "`" << prefix << row.key;
  if (!axesOf(row).empty()) os << "[" << index << "]";
  os << "` must be ";
  if (std::isinf(row.hi)) {
    os << (row.lo_open ? "> " : ">= ") << row.lo;
  } else {
    os << "in " << (row.lo_open ? "(" : "[") << row.lo << ", " << row.hi << (row.hi_open ? ")" : "]");
    if (row.unit[0] != '\0') os << " " << row.unit;
  }
  os << ", got " << v;
  return os.str();
}

std::string checkLiveParam(const std::string& group, const std::string& key, const std::string& prefix,
                           int index, double v) {
  const LiveParamRow* row = findLiveParamRow(group, key, index);
  if (!row) return "no range for `" + prefix + key + "[" + std::to_string(index) + "]` in live_param_table.h";
  return checkLiveParam(*row, prefix, index, v);
}

}  // namespace aerial_phri
