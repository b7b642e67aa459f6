// The rules an Options::Check() is made of (shared/STYLE.md: options check themselves, as Ceres'
// Solver::Options::IsValid and COLMAP's RANSACOptions::Check do). Each rule is Ok or an Error
// that names the field as the engineer writes it and the value it got, e.g.
// "texel_size_m must be > 0 (got -0.01)", so that the CLI and the window can show it unchanged.
// One set of rules, so that every Check() words the same mistake the same way.
#pragma once

#include <cmath>
#include <initializer_list>
#include <sstream>
#include <string>

#include "plumbline/util/result.hpp"

namespace plumbline::option_rules {

// A value as a message shows it (6 significant digits: -0.01, 1e+09, inf, nan).
inline std::string Shown(double value) {
  std::ostringstream s;
  s << value;
  return s.str();
}

inline Error Bad(const std::string& field, const std::string& rule, const std::string& got) {
  return Error{field + " must be " + rule + " (got " + got + ")"};
}

// A finite number (a NaN or an infinity cannot be a margin, size or tolerance).
inline Status Finite(const std::string& field, double value) {
  if (!std::isfinite(value)) return Bad(field, "a finite number", Shown(value));
  return Ok{};
}

// finite and > 0: a size or a scale.
inline Status Positive(const std::string& field, double value) {
  if (!std::isfinite(value)) return Bad(field, "a finite number > 0", Shown(value));
  if (!(value > 0)) return Bad(field, "> 0", Shown(value));
  return Ok{};
}

// finite and >= 0: a tolerance, a margin or a sigma.
inline Status NotNegative(const std::string& field, double value) {
  if (!std::isfinite(value)) return Bad(field, "a finite number >= 0", Shown(value));
  if (!(value >= 0)) return Bad(field, ">= 0", Shown(value));
  return Ok{};
}

// >= 0 or +infinity, for a limit where infinity means "no limit" (NaN is refused).
inline Status NotNegativeOrInfinite(const std::string& field, double value) {
  if (!(value >= 0)) return Bad(field, ">= 0", Shown(value));
  return Ok{};
}

// finite and >= min.
inline Status AtLeast(const std::string& field, double value, double min) {
  if (!std::isfinite(value)) return Bad(field, "a finite number >= " + Shown(min), Shown(value));
  if (!(value >= min)) return Bad(field, ">= " + Shown(min), Shown(value));
  return Ok{};
}

// In [lo, hi] (NaN is refused): an angle, a fraction, a score.
inline Status InRange(const std::string& field, double value, double lo, double hi) {
  if (!(value >= lo && value <= hi))
    return Bad(field, "in [" + Shown(lo) + ", " + Shown(hi) + "]", Shown(value));
  return Ok{};
}

// In (lo, hi), ends excluded.
inline Status InOpenRange(const std::string& field, double value, double lo, double hi) {
  if (!(value > lo && value < hi))
    return Bad(field, "in (" + Shown(lo) + ", " + Shown(hi) + ")", Shown(value));
  return Ok{};
}

inline Status Fraction(const std::string& field, double value) {
  return InRange(field, value, 0, 1);
}

// A count (iterations, threads, pixels, a radius) of at least min.
inline Status CountAtLeast(const std::string& field, long long value, long long min) {
  if (value < min) return Bad(field, ">= " + std::to_string(min), std::to_string(value));
  return Ok{};
}

inline Status CountInRange(const std::string& field, long long value, long long lo, long long hi) {
  if (value < lo || value > hi)
    return Bad(field, "in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
               std::to_string(value));
  return Ok{};
}

// The lower end of a range no greater than the upper end.
inline Status NotAbove(const std::string& lo_field, double lo, const std::string& hi_field,
                       double hi) {
  if (!(lo <= hi)) return Bad(lo_field, "<= " + hi_field, Shown(lo) + " > " + Shown(hi));
  return Ok{};
}

inline Status NotEmpty(const std::string& field, const std::string& value) {
  if (value.empty()) return Error{field + " must not be empty"};
  return Ok{};
}

// A nested Options' error with the member's name in front: "refine.final_gate_m must be ...".
inline Status Within(const std::string& member, const Status& nested) {
  if (!nested) return Error{member + "." + nested.error().message};
  return Ok{};
}

// The first rule that fails, in the order written, else Ok.
inline Status FirstError(std::initializer_list<Status> rules) {
  for (const Status& s : rules)
    if (!s) return s;
  return Ok{};
}

}  // namespace plumbline::option_rules
