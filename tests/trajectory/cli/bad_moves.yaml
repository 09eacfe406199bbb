# A moves file with a misspelt key (the CLI test expects file:line: key: what).
moves:
  - to: [0.0, 0.0, -0.95]
  - to: [0.1, 0.0, -0.95]
    blnd: 0.01
