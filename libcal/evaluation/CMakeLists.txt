# evaluation: a model against the truth (Section 7.1, eq. 41; 3D sensors:
# Section 7.2, eq. 42) and the
# nominal-model baseline (docs/evaluation.md).
robocal_add_module(NAME evaluation
  SOURCES
    src/evaluation.cc
    src/nominal_model.cc
    src/scan_evaluation.cc
  DEPENDS util geometry kinematics sensor scene estimation adjustment simulation)
