#include "pipelines/config/material_table.hpp"

namespace granfem::config {
namespace {

Material read_linear_elastic(const JsonReader& r) {
  LinearElastic m;  // defaults: the paper's steel (Kabir & Lovell 2008, sec. 3)
  r.number("E", m.E, Quantity::stress, positive(), "Young's modulus");
  // nu < 0.5: plane strain lambda = E nu / ((1+nu)(1-2nu)) is infinite at 0.5.
  Bounds nu_bounds{-1.0, 0.5, true, true};
  r.number("nu", m.nu, Quantity::none, nu_bounds, "Poisson's ratio");
  r.number("rho", m.rho, Quantity::density, positive(), "density");
  return m;
}

}  // namespace

const std::vector<MaterialEntry>& material_table() {
  static const std::vector<MaterialEntry> table = {
      {"linear_elastic", &read_linear_elastic,
       "isotropic linear elastic in the co-rotated frame: E [Pa], nu [-], rho [kg/m^3]"},
  };
  return table;
}

Material read_material(const JsonReader& r) {
  std::vector<std::string> names;
  for (const auto& e : material_table()) names.emplace_back(e.keyword);
  std::string model = "linear_elastic";
  r.keyword("model", model, names, "material model (the material table)");
  for (const auto& e : material_table())
    if (model == e.keyword) {
      Material m = e.read(r);
      r.reject_unknown_keys();
      return m;
    }
  return LinearElastic{};
}

}  // namespace granfem::config
