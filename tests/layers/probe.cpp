// Layer probe (tests/CMakeLists.txt, "layers.*"): compiled with one layer's
// include root and the header named by PROBE_HEADER. A header of a folder
// the layer may not use is not found there, so the include fails to build.
#include PROBE_HEADER

int main() { return 0; }
