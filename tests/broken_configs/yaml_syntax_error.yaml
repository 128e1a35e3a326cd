# Broken on purpose: yaml syntax error. Expected: <file>: YAML syntax error
name: broken
units: {length: m, mass: kg
reference: [
