// Physical units: a value in a scenario may carry a unit ("55 um", "130 Hz",
// "1 bar", "2.5e-5 s", "9.81 m/s^2"). Each is parsed into an SI factor and a
// dimension (exponents of length, mass, time, temperature); the dimension is
// checked against the parameter's declared unit and the value converted to SI.
//
// Grammar of a unit expression: terms separated by '*', ' ' (product) or '/'
// (divides the next term only), each term a symbol with an optional SI prefix
// and an optional integer exponent: "kg/m^3", "N/m", "Pa s", "m s^-2", "1/s".
#pragma once
#include <array>
#include <string>
#include <string_view>

namespace granflow {

struct Dimension {
  std::array<int, 4> exp{0, 0, 0, 0};  // length, mass, time, temperature
  bool operator==(const Dimension&) const = default;
  bool dimensionless() const { return exp == std::array<int, 4>{0, 0, 0, 0}; }
  std::string str() const;  // "m kg^-1 s^-2", or "1" for dimensionless
};

struct Unit {
  double factor = 1.0;  // multiply a value in this unit by factor to get SI
  Dimension dim;
};

// Parses a unit expression; throws std::invalid_argument with a readable
// message ("unknown unit symbol 'mph'") on failure. "" and "1" are dimensionless.
Unit parse_unit(std::string_view text);

// Splits "55 um" into number and unit; "7" gives a dimensionless plain number.
// Throws std::invalid_argument when the text is not a finite number
// optionally followed by a unit.
struct Quantity {
  double value = 0;       // as written
  std::string unit_text;  // as written, trimmed ("" when absent)
  Unit unit;
  double si() const { return value * unit.factor; }
};
Quantity parse_quantity(std::string_view text);

// Parses a plain finite number (no unit), accepting the YAML spellings of
// decimal numbers. Returns false when the text is not one.
bool parse_number(std::string_view text, double& out);

}  // namespace granflow
