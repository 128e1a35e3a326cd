"""Studies: the workflow verbs (analyze, ...) built on the disciplines; no physics here."""
