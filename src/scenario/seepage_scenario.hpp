#pragma once
// Reads a seepage-only scenario ([simulation] kind = "seepage", S1) into a
// fluid::SeepageSpec. Sections and keys (SI numbers or strings with units):
//   [simulation] kind = "seepage", name
//   [fluid]   model ("dfmdem" | "thesis"), scheme ("implicit" | "explicit" | "steady"),
//             dt [s], viscosity [Pa s], compressibility [1/Pa, number]
//   [column]  mesh ("1d" | "3d"), length [m], dx [m], porosity [-], permeability [m^2],
//             width [m] (3d), lattice_xy (3d), jitter (3d, fraction of the spacing)
//   [loading] p_top [Pa], p_bottom [Pa], bottom ("outlet" | "impermeable"), p_initial [Pa]
//   [output]  times [s] (array, ascending)
// Throws dfmdem::ScenarioError naming the file, key and allowed range.
#include <string>

#include "fluid/seepage.hpp"
#include "scenario/scenario_reader.hpp"

namespace dfmdem {

struct SeepageScenario {
  std::string name;
  std::string model;
  fluid::SeepageSpec spec;
};

SeepageScenario read_seepage_scenario(const std::string& path);
SeepageScenario read_seepage_scenario(ScenarioReader& reader);

}  // namespace dfmdem
