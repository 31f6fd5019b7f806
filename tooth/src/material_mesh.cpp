#include "molar/tooth/material_mesh.hpp"

namespace molar::tooth {

std::string_view material_name(Material m) noexcept {
  switch (m) {
    case Material::outside:
      return "outside";
    case Material::enamel:
      return "enamel";
    case Material::dentine:
      return "dentine";
    case Material::pulp:
      return "pulp";
  }
  return "unknown";
}

std::optional<Material> parse_material(std::string_view name) noexcept {
  if (name == "enamel") return Material::enamel;
  if (name == "dentine") return Material::dentine;
  if (name == "pulp") return Material::pulp;
  return std::nullopt;
}

}  // namespace molar::tooth
