# SPEC.md §2 and §6: restitution per species pair, bronze-bronze 0.2,
# bronze-glass 0.4, glass-glass 0.6; the walls keep the law's own 0.97.
# k_t is derived again for each pair from its e (SPEC §2), since the pairs
# do not set it. At 55 Hz, Gamma = 11 (SPEC does not give the shaking).
extends: air_55Hz_G11.yaml

simulation:
  output: runs/restitution_pairs_55Hz_G11

components:
  contact:
    pairs:
      - {species: [bronze, bronze], restitution: 0.2}
      - {species: [bronze, glass], restitution: 0.4}
      - {species: [glass, glass], restitution: 0.6}
