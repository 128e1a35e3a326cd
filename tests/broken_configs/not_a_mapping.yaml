# Broken on purpose: not a mapping. Expected: <file>: must hold a mapping
- name: broken
- units: m
