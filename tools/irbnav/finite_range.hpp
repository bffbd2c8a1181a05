#pragma once
// finiteRange(min, max): the check of every numeric option of irbnav, CLI::Range's bounds and message, and no
// NaN. CLI11's Range only compares, and every comparison with a NaN is false, so `--ped-speed-sigma nan`
// passed it and reached the filter; an infinity is out of any finite range already (docs/formats.md,
// "Plausibility limits").
#include <cmath>
#include <string>

#include <CLI/CLI.hpp>

namespace irbnav::tools {

template <typename T>
CLI::Validator finiteRange(T min, T max) {
  const CLI::Range range(min, max);
  return CLI::Validator(
      [range](std::string& in) -> std::string {
        double x = 0.0;
        if (CLI::detail::lexical_cast(in, x) && std::isnan(x)) return "Value " + in + " is not a number";
        return range(in);
      },
      range.get_description());
}

}  // namespace irbnav::tools
