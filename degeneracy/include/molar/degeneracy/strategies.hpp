#pragma once
/// \file strategies.hpp
/// The strategy table: every degeneracy strategy, as types for a backend B, in the order tables
/// list them. Adding a strategy is its header plus one entry here.
#include <tuple>

#include "molar/degeneracy/none.hpp"
#include "molar/degeneracy/perturb.hpp"
#include "molar/degeneracy/reject.hpp"
#include "molar/degeneracy/steiner.hpp"
#include "molar/degeneracy/symbolic.hpp"

namespace molar::degeneracy {

template <class B>
using Strategies =
    std::tuple<NoneStrategy, SymbolicStrategy, RejectStrategy<B>, PerturbStrategy, SteinerStrategy<B>>;

}  // namespace molar::degeneracy
