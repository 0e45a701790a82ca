#include "core/common/option_checks.h"

#include <cmath>
#include <cstdio>

namespace fleetslam {
namespace {

// Ten significant digits: 0.1 stays "0.1", and a value just inside a bound does not print as the bound.
std::string Number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

}  // namespace

OptionChecks& OptionChecks::Check(bool ok, const std::string& name, const std::string& range, double value) {
  if (ok_ && !ok) Fail(name + ": must be " + range + ", got " + Number(value));
  return *this;
}

OptionChecks& OptionChecks::Above(const std::string& name, double value, double lo) {
  return Check(std::isfinite(value) && value > lo, name, "> " + Number(lo), value);
}
OptionChecks& OptionChecks::AtLeast(const std::string& name, double value, double lo) {
  return Check(std::isfinite(value) && value >= lo, name, ">= " + Number(lo), value);
}
OptionChecks& OptionChecks::Below(const std::string& name, double value, double hi) {
  return Check(std::isfinite(value) && value < hi, name, "< " + Number(hi), value);
}
OptionChecks& OptionChecks::AtMost(const std::string& name, double value, double hi) {
  return Check(std::isfinite(value) && value <= hi, name, "<= " + Number(hi), value);
}
OptionChecks& OptionChecks::InClosed(const std::string& name, double value, double lo, double hi) {
  return Check(std::isfinite(value) && value >= lo && value <= hi, name, "in [" + Number(lo) + ", " + Number(hi) + "]", value);
}
OptionChecks& OptionChecks::InOpen(const std::string& name, double value, double lo, double hi) {
  return Check(std::isfinite(value) && value > lo && value < hi, name, "in (" + Number(lo) + ", " + Number(hi) + ")", value);
}
OptionChecks& OptionChecks::InLeftOpen(const std::string& name, double value, double lo, double hi) {
  return Check(std::isfinite(value) && value > lo && value <= hi, name, "in (" + Number(lo) + ", " + Number(hi) + "]", value);
}
OptionChecks& OptionChecks::Finite(const std::string& name, double value) {
  return Check(std::isfinite(value), name, "finite", value);
}

OptionChecks& OptionChecks::Above(const std::string& name, double value, const std::string& lo_name, double lo) {
  return Check(std::isfinite(value) && value > lo, name, "> " + lo_name + " (" + Number(lo) + ")", value);
}
OptionChecks& OptionChecks::AtLeast(const std::string& name, double value, const std::string& lo_name, double lo) {
  return Check(std::isfinite(value) && value >= lo, name, ">= " + lo_name + " (" + Number(lo) + ")", value);
}
OptionChecks& OptionChecks::AtMost(const std::string& name, double value, const std::string& hi_name, double hi) {
  return Check(std::isfinite(value) && value <= hi, name, "<= " + hi_name + " (" + Number(hi) + ")", value);
}

OptionChecks& OptionChecks::Require(bool ok, const std::string& name, const std::string& message) {
  if (ok_ && !ok) Fail(name + ": " + message);
  return *this;
}

void OptionChecks::Fail(const std::string& message) {
  ok_ = false;
  if (error_ != nullptr) *error_ = message;
}

}  // namespace fleetslam
