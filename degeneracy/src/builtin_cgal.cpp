// The registry entry of the `cgal` backend: BasicTriangulation<Cgal, S> for every strategy S.
#include "molar/degeneracy/registry_entry.hpp"
#include "molar/predicates/cgal.hpp"

template molar::degeneracy::BackendInfo molar::degeneracy::builtin_entry<molar::predicates::Cgal>();
