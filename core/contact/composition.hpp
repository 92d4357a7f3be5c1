#pragma once
// The registered sub-models as one std::variant per role, the catalogue the scenario parser and
// its reference page read, and the composition of a contact from a law's choices. A contact holds
// one alternative of each role, chosen once at set-up; the DEM's kernel visits them per contact
// (a jump table, no virtual call).
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "core/contact/all_submodels.hpp"  // generated: every header of core/contact/submodels/
#include "core/contact/submodel.hpp"
#include "core/error.hpp"

namespace roughgas::contact {

struct RegistryEnd {
  static constexpr Role role = static_cast<Role>(kRoles);  // of no role: closes the list
};
#define ROUGHGAS_CONTACT_SUBMODEL(T) T,
using Registered = std::tuple<
#include "core/contact/registry.hpp"
    RegistryEnd>;
#undef ROUGHGAS_CONTACT_SUBMODEL

namespace detail {
template <Role R, class Tuple>
struct OfRole;
template <Role R, class... T>
struct OfRole<R, std::tuple<T...>> {
  using type =
      decltype(std::tuple_cat(std::declval<std::conditional_t<T::role == R, std::tuple<T>, std::tuple<>>>()...));
};
template <class Tuple>
struct VariantOf;
template <class... T>
struct VariantOf<std::tuple<T...>> {
  using type = std::variant<T...>;
};
}  // namespace detail

// Every registered sub-model of role R, in registration order.
template <Role R>
using OfRole = typename detail::VariantOf<typename detail::OfRole<R, Registered>::type>::type;
using Normal = OfRole<Role::normal>;
using Damping = OfRole<Role::damping>;
using Tangential = OfRole<Role::tangential>;
using Rolling = OfRole<Role::rolling>;
using Twisting = OfRole<Role::twisting>;

// A registered sub-model as the scenario reference describes it.
struct CatalogueEntry {
  Role role;
  std::string_view name;
  std::string_view summary;
  std::vector<Coefficient> coefficients;
};
const std::vector<CatalogueEntry>& catalogue();
const RoleInfo& role_info(Role role);
std::vector<std::string_view> names(Role role);  // default first

// The alternative of `Variant` called `name`, built by its make(args...).
template <class Variant, std::size_t I = 0, class... Args>
Variant make_named(std::string_view name, const Args&... args) {
  if constexpr (I == std::variant_size_v<Variant>) {
    throw InputError(std::string("no contact sub-model called '") + std::string(name) + "'");
  } else {
    using T = std::variant_alternative_t<I, Variant>;
    if (T::name == name) return Variant(std::in_place_index<I>, T::make(args...));
    return make_named<Variant, I + 1>(name, args...);
  }
}

// One contact type's sub-models.
struct Composition {
  Normal normal;
  Damping damping;
  Tangential tangential;
  Rolling rolling;
  Twisting twisting;
};

// `submodels` maps role keys to names (a contact law's, with any an effect sets in their place).
inline Composition compose(const Setup& setup, const std::map<std::string, std::string>& submodels) {
  auto name = [&](Role r) -> const std::string& { return submodels.at(std::string(role_info(r).key)); };
  Normal normal = make_named<Normal>(name(Role::normal), setup);
  Damping damping =
      std::visit([&](const auto& n) { return make_named<Damping>(name(Role::damping), setup, n); }, normal);
  return {std::move(normal), std::move(damping), make_named<Tangential>(name(Role::tangential), setup),
          make_named<Rolling>(name(Role::rolling), setup), make_named<Twisting>(name(Role::twisting), setup)};
}

}  // namespace roughgas::contact
