// The registry entry of the `adaptive` backend: BasicTriangulation<Adaptive, S> for every strategy S.
#include "molar/degeneracy/registry_entry.hpp"
#include "molar/predicates/adaptive.hpp"

template molar::degeneracy::BackendInfo molar::degeneracy::builtin_entry<molar::predicates::Adaptive>();
