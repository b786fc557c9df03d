// The one list of (dimension, precision) instantiations, shared by the OpenMP sources and the
// CUDA sources so the two cannot drift (STYLE.md, 1). Define GW_INSTANTIATE(Dim, Real) first.
GW_INSTANTIATE(2, float)
GW_INSTANTIATE(2, double)
GW_INSTANTIATE(3, float)
GW_INSTANTIATE(3, double)
