"""Readers and writers of other programs' formats: the .stab file, polar CSV tables (later AVL,
OpenVSP, DAVE-ML, JSBSim). Each takes or returns plain data; none runs an analysis."""
