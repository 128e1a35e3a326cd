"""Readers and writers of other programs' formats: VSPAERO's .stab and AVL's ST listing (each with its
reader), polar CSV tables, DAVE-ML decks, JSBSim aircraft, S-119 time histories, the thesis tables. Each
takes or returns plain data; none runs an analysis."""
