# A moves file whose second target is out of reach.
start: [0.0, 0.0, -0.95]
moves:
  - to: [0.1, 0.0, -0.95]
  - to: [0.9, 0.0, -0.95]
