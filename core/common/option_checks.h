// Range checks for an options struct's IsValid(std::string* error), so that every option's error reads the
// same: "<name>: must be <range>, got <value>". The first failed check writes the message to *error (when
// error is not null); later checks do nothing. `name` is the option's path in the struct. A struct holding
// another checks it with Member, which puts the member's name in front, and the config loader puts the YAML
// section in front, so that the message names the key:
//   engine.road_boundaries.challenge_after_m: must be > 0, got -1
//
//   bool FooOptions::IsValid(std::string* error) const {
//     return OptionChecks(error).Positive("length_m", length_m).Member("inner", inner).ok();
//   }
#pragma once

#include <string>
#include <type_traits>

namespace fleetslam {

class OptionChecks {
 public:
  explicit OptionChecks(std::string* error) : error_(error) {}

  // Finite numbers: > lo, >= lo, < hi, <= hi; in [lo, hi], (lo, hi), (lo, hi].
  OptionChecks& Above(const std::string& name, double value, double lo);
  OptionChecks& AtLeast(const std::string& name, double value, double lo);
  OptionChecks& Below(const std::string& name, double value, double hi);
  OptionChecks& AtMost(const std::string& name, double value, double hi);
  OptionChecks& InClosed(const std::string& name, double value, double lo, double hi);
  OptionChecks& InOpen(const std::string& name, double value, double lo, double hi);
  OptionChecks& InLeftOpen(const std::string& name, double value, double lo, double hi);
  OptionChecks& Positive(const std::string& name, double value) { return Above(name, value, 0.0); }
  OptionChecks& NonNegative(const std::string& name, double value) { return AtLeast(name, value, 0.0); }
  OptionChecks& Finite(const std::string& name, double value);
  // Against another option, or an expression of options, named in the message:
  //   roi_outer_m: must be > roi_inner_m (1.8), got 0.5
  OptionChecks& Above(const std::string& name, double value, const std::string& lo_name, double lo);
  OptionChecks& AtLeast(const std::string& name, double value, const std::string& lo_name, double lo);
  OptionChecks& AtMost(const std::string& name, double value, const std::string& hi_name, double hi);

  // Integers (counts, sizes, milliseconds): >= lo; in [lo, hi].
  template <typename Int, typename = std::enable_if_t<std::is_integral_v<Int>>>
  OptionChecks& AtLeast(const std::string& name, Int value, long long lo) {
    if (ok_ && Compare(value, lo) < 0) Fail(name + ": must be >= " + std::to_string(lo) + ", got " + std::to_string(value));
    return *this;
  }
  template <typename Int, typename = std::enable_if_t<std::is_integral_v<Int>>>
  OptionChecks& InClosed(const std::string& name, Int value, long long lo, long long hi) {
    if (ok_ && (Compare(value, lo) < 0 || Compare(value, hi) > 0)) {
      Fail(name + ": must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(value));
    }
    return *this;
  }

  // Any other condition: "<name>: <message>" unless `ok`.
  OptionChecks& Require(bool ok, const std::string& name, const std::string& message);
  // The member's own IsValid, its message after "<name>.".
  template <typename Options>
  OptionChecks& Member(const std::string& name, const Options& member) {
    std::string e;
    if (ok_ && !member.IsValid(&e)) Fail(name + "." + e);
    return *this;
  }

  bool ok() const { return ok_; }

 private:
  // The sign of value - bound, for integers of either signedness.
  template <typename Int>
  static int Compare(Int value, long long bound) {
    if constexpr (std::is_signed_v<Int>) {
      const long long v = value;
      return v < bound ? -1 : (v > bound ? 1 : 0);
    } else {
      if (bound < 0) return 1;
      const unsigned long long v = value, b = static_cast<unsigned long long>(bound);
      return v < b ? -1 : (v > b ? 1 : 0);
    }
  }
  // "<name>: must be <range>, got <value>" unless `ok`.
  OptionChecks& Check(bool ok, const std::string& name, const std::string& range, double value);
  void Fail(const std::string& message);

  std::string* error_;
  bool ok_ = true;
};

}  // namespace fleetslam
