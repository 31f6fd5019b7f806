// The registry entry of the `floating` backend: BasicTriangulation<Floating, S> for every strategy S.
#include "molar/degeneracy/registry_entry.hpp"
#include "molar/predicates/floating.hpp"

template molar::degeneracy::BackendInfo molar::degeneracy::builtin_entry<molar::predicates::Floating>();
