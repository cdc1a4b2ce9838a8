lf_add_library(guidance
  SOURCES
    adapter.cpp
    chain.cpp
    config.cpp
    constraint_io.cpp
    constraints.cpp
    feet.cpp
    group.cpp
    ksa_losses.cpp
    ksa_objective.cpp
    pace_controller.cpp
    pace_edit.cpp
    shapes.cpp
    steer.cpp
    trajectory.cpp
    trajectory_io.cpp
  DEPS lf::core lf::io lf::motion lf::diffusion lf::kernels)
