# irbnav_core: the navigation core. Sees Eigen and the hal types only; firmware-grade flags.
add_library(irbnav_core STATIC
  src/drift_estimator.cpp
  src/aid_sources.cpp
  src/carrying_mode.cpp
  src/step_detector.cpp
  src/error_state_filter.cpp
  src/filter_navigator.cpp
  src/fix_derivation.cpp
  src/dsp/allan_deviation.cpp
  src/dsp/wavelet.cpp
  src/dsp/wavelet_denoise.cpp
  src/fix_queue.cpp
  src/measurement_update.cpp
  src/gravity.cpp
  src/navigator.cpp
  src/sensor_error_model.cpp
  src/strapdown.cpp
  src/strapdown_check.cpp
  src/synthetic_motion.cpp
  src/velocity_bias_estimator.cpp
)
add_library(irbnav::core ALIAS irbnav_core)
target_include_directories(irbnav_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(irbnav_core PUBLIC irbnav_hal Eigen3::Eigen)
irbnav_strict(irbnav_core)
if(IRBNAV_EIGEN_ASSERT_HOOK)
  target_compile_definitions(irbnav_core PUBLIC IRBNAV_EIGEN_ASSERT_HOOK=1)
endif()
if(IRBNAV_HEAP_GUARD)
  # Eigen checks every heap allocation it would make against a run-time switch the tests turn off.
  target_compile_definitions(irbnav_core PUBLIC EIGEN_RUNTIME_NO_MALLOC=1)
endif()
if(IRBNAV_BARE_METAL)
  # Any Eigen heap allocation is a hard error on the firmware (asserts are compiled out by NDEBUG; the
  # firmware's symbol check is the proof that none is linked).
  target_compile_definitions(irbnav_core PUBLIC EIGEN_NO_MALLOC=1 EIGEN_NO_IO=1)
  # The image is built for size (-Os), but the core is the loop's work: at -Os Eigen's small kernels stay
  # out-of-line calls, and -O2 halves the instructions of a loop step and of a replay (docs/firmware.md,
  # "Cost on the MCU") for a few kB of flash. The last -O on the line wins.
  target_compile_options(irbnav_core PRIVATE ${IRBNAV_M4_CORE_OPTIMIZE})
endif()
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 14
   AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  # GCC 12 on x86-64 vectorises two-float tails (V2SF) with four-lane SSE instructions whose upper lanes
  # hold whatever the register held: a 6×6 float JacobiSVD's `matrix / scale` divided a stale signalling
  # NaN there and raised FE_INVALID with every result correct (seen in gdb: divisor {2, 2, 1, 1}, dividend
  # {-0.82, 0.40, 1.7e-30, sNaN}). The float core must leave the IEEE flags clean (the tests check them),
  # so the file holding it is built without the SLP vectoriser that makes those tails (the loop
  # vectoriser stays). Only there: on the strapdown it would cost 30 % of the replay's speed.
  set_source_files_properties(src/velocity_bias_estimator.cpp PROPERTIES COMPILE_OPTIONS -fno-tree-slp-vectorize)
endif()
