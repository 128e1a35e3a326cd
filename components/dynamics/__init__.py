"""Flight dynamics: DAVE-ML models, 6-DOF rigid-body equations over a flat or WGS-84 rotating Earth,
integrators, S-119 named outputs (DYNASIM lineage). Kernels only: no OpenMDAO import."""
