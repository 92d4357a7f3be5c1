#include <stdexcept>

#include "core/contact/composition.hpp"

namespace roughgas::contact {

namespace {

template <class T>
void add_entry(std::vector<CatalogueEntry>& out) {
  if constexpr (!std::is_same_v<T, RegistryEnd>)
    out.push_back({T::role, T::name, T::summary, {T::coefficients.begin(), T::coefficients.end()}});
}

}  // namespace

const std::vector<CatalogueEntry>& catalogue() {
  static const std::vector<CatalogueEntry> entries = [] {
    std::vector<CatalogueEntry> out;
    std::apply([&](const auto&... t) { (add_entry<std::decay_t<decltype(t)>>(out), ...); }, Registered{});
    return out;
  }();
  return entries;
}

const RoleInfo& role_info(Role role) {
  for (const RoleInfo& r : kRoleKeys)
    if (r.role == role) return r;
  throw std::logic_error("contact sub-model role without a scenario key");
}

std::vector<std::string_view> names(Role role) {
  std::vector<std::string_view> out;
  for (const CatalogueEntry& e : catalogue())
    if (e.role == role) out.push_back(e.name);
  return out;
}

std::map<std::string, std::string> default_submodels() {
  std::map<std::string, std::string> out;
  for (const RoleInfo& r : kRoleKeys) out[std::string(r.key)] = std::string(names(r.role).front());
  return out;
}

std::map<std::string, double> default_coefficients() {
  std::map<std::string, double> out;
  for (const CatalogueEntry& e : catalogue())
    for (const Coefficient& c : e.coefficients) out.emplace(std::string(c.key), c.default_value);
  return out;
}

}  // namespace roughgas::contact
