#pragma once
// The reference overlay: CGAL's Arrangement_2 over the exact-constructions kernel, each input
// inserted as an arrangement whose vertices, edges and faces carry their input numbers, and
// CGAL::overlay with traits that record how every meta-vertex, edge and face arose.
//
// Slow (exact constructions for every crossing) and kept in its own target, which compiles
// slowly; it exists to check the fast implementation in tests and benchmarks.
#include "exact/overlay.h"

namespace topomap::exact {

Overlay overlay_reference(const PlanarTriangulation& a, const PlanarTriangulation& b);

}  // namespace topomap::exact
