// Compiled by the layer check (CMakeLists.txt here) against one layer's library, with
// CDAS_PROBE_HEADER naming a header of another layer: it builds only when that layer is below.
#include CDAS_PROBE_HEADER

int cdas_layer_probe() { return 0; }
