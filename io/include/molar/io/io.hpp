#pragma once
/// \file io.hpp
/// Everything of molar::io at once: errors, atomic writing, the canonical `.tets` form, point and
/// mesh readers and writers. Include the narrower headers where one is enough.
#include "molar/io/atomic.hpp"
#include "molar/io/error.hpp"
#include "molar/io/mesh.hpp"
#include "molar/io/paths.hpp"
#include "molar/io/points.hpp"
#include "molar/io/tets.hpp"
