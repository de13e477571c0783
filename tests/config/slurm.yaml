# A small ride sweep that replaces tests/config/test.yaml's in tests/test_sweep.py and tests/test_slurm.py
# (conftest.config_with):
# 2 fills x 2 classes x 2 speeds x 3 seeds x 2 slosh = 48 scenarios in 3 jobs. The source is the paper's
# Table 4 (read from a file, so the same bits on every run; the FEM `theory` source is not bit-reproducible
# between processes while its eigsh starts from a random vector).
sweep:
  small:
    source: paper_table4
    fills: [0.3, 0.5]
    road_classes: [C, E]
    speeds: [1.4, 2.8]
    seeds: [1, 2, 3]
    coherence: isotropic
    duration: 4.0
    dt: 0.002
    batches: 3
