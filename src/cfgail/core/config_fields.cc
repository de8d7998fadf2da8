#include "cfgail/core/config_fields.h"

#include <cmath>
#include <cstdlib>
#include <limits>

namespace cfgail {
namespace {

// "inf" or a number, the whole of `text` (spaces around it allowed)
double ParseBound(const std::string& text, const std::string& range) {
  const size_t begin = text.find_first_not_of(' ');
  const size_t end = text.find_last_not_of(' ');
  const std::string bound = begin == std::string::npos ? "" : text.substr(begin, end - begin + 1);
  if (bound == "inf") return std::numeric_limits<double>::infinity();
  if (bound == "-inf") return -std::numeric_limits<double>::infinity();
  char* stop = nullptr;
  const double value = std::strtod(bound.c_str(), &stop);
  if (bound.empty() || *stop != '\0') {
    throw Error("config field range '" + range + "': expected a number or inf, got '" + bound +
                "'");
  }
  return value;
}

// a bound as the range text writes it: 1000000, not 1e+06
std::string BoundText(double value) {
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  if (value == std::floor(value) && std::abs(value) < 1e15) {
    return std::to_string(static_cast<long long>(value));
  }
  return Json(value).dump();
}

}  // namespace

Bounds ParseBounds(const std::string& range) {
  const size_t comma = range.find(',');
  if (range.size() < 5 || comma == std::string::npos ||
      (range.front() != '[' && range.front() != '(') ||
      (range.back() != ']' && range.back() != ')')) {
    throw Error("config field range '" + range + "': expected [lo, hi] with ( or ) for open ends");
  }
  Bounds b;
  b.lo_open = range.front() == '(';
  b.hi_open = range.back() == ')';
  b.lo = ParseBound(range.substr(1, comma - 1), range);
  b.hi = ParseBound(range.substr(comma + 1, range.size() - comma - 2), range);
  if (!(b.lo <= b.hi)) throw Error("config field range '" + range + "': lo must be <= hi");
  return b;
}

bool Bounds::Contains(double value) const {
  const bool above = lo_open ? value > lo : value >= lo;
  const bool below = hi_open ? value < hi : value <= hi;
  return above && below;
}

std::string Bounds::Describe() const {
  if (std::isinf(hi)) return std::string(lo_open ? "> " : ">= ") + BoundText(lo);
  return std::string("in ") + (lo_open ? "(" : "[") + BoundText(lo) + ", " + BoundText(hi) +
         (hi_open ? ")" : "]");
}

}  // namespace cfgail
