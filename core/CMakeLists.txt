# pipewalker::core — the physics. No TBB, no HDF5, no I/O.
# PIPEWALKER_NATIVE=ON compiles the core for this machine's instruction set (-march=native);
# results agree with the portable build within 1e-12 relative (FMA contraction), and
# build_instruction_set() says which one a binary uses (files record it).
option(PIPEWALKER_NATIVE "Compile the core with -march=native" OFF)

add_library(pipewalker_core
  parameters.cpp
  model.cpp
  kinematics.cpp
  gait.cpp
  leg_dynamics.cpp
  reactions.cpp
  step.cpp
  scaled_step.cpp
  speed_limit.cpp
  kinematic_pass.cpp
  sample_statics.cpp
  speed_screen.cpp
  envelope_roots.cpp
  speed_solve.cpp
  minmax_solve.cpp
  speed_margins.cpp
  speed_scan.cpp
  speed_steps.cpp
  polynomial.cpp
  build_info.cpp
  body_frame.cpp
  limit_use.cpp
  user_keys.cpp
)
add_library(pipewalker::core ALIAS pipewalker_core)
target_include_directories(pipewalker_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/pipewalker>)
target_compile_features(pipewalker_core PUBLIC cxx_std_20)
target_link_libraries(pipewalker_core PRIVATE pipewalker::warnings Eigen3::Eigen)
target_compile_definitions(pipewalker_core PUBLIC PIPEWALKER_VERSION="${PIPEWALKER_VERSION_STRING}")
# Eigen's own assertions off in the core's inner loops; no -ffast-math anywhere.
target_compile_definitions(pipewalker_core PRIVATE EIGEN_NO_DEBUG)
# The exact speed limit's sample loops (core/simd.hpp) take square roots; without errno (which
# only a negative argument would set) the compiler vectorises them. sqrt stays correctly rounded:
# same bits.
set_source_files_properties(kinematic_pass.cpp sample_statics.cpp speed_screen.cpp speed_margins.cpp
                            PROPERTIES COMPILE_OPTIONS -fno-math-errno)

if(PIPEWALKER_NATIVE)
  target_compile_options(pipewalker_core PRIVATE -march=native -Wno-maybe-uninitialized)
endif()

# Installed: the library and its headers (include/pipewalker/core/), in the package config.
pipewalker_install_library(pipewalker_core core)
