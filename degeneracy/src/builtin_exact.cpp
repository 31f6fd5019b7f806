// The registry entry of the `exact` backend: BasicTriangulation<Exact, S> for every strategy S.
#include "molar/degeneracy/registry_entry.hpp"
#include "molar/predicates/exact.hpp"

template molar::degeneracy::BackendInfo molar::degeneracy::builtin_entry<molar::predicates::Exact>();
