# The physics core: plain C++, no GL, OpenCL or ImGui.
add_library(sss_core STATIC
  parameter_error.cpp
  medium.cpp
  geometry.cpp
  dipole.cpp
  bessel_blocks.cpp
  sphere_series.cpp
  legendre_sum.cpp
  series_summer.cpp
  sphere_profile.cpp
  materials.cpp
  kelvin_reference.cpp
  extended_reference.cpp
  naive_series.cpp
  curvature_study.cpp
  monte_carlo.cpp
  monte_carlo_environment.cpp
  monte_carlo_ellipsoid.cpp
  numerics/quadrature.cpp
  lighting/distant_light.cpp
  lighting/entering_moments.cpp
  lighting/kernel_coefficients.cpp
  lighting/penner.cpp
  lighting/preintegrated_lut.cpp
  lighting/lit_beam.cpp
  lighting/spherical_harmonics.cpp
  lighting/environment.cpp
  lighting/environment_response.cpp
  lighting/band_factors.cpp
  sphere/sphere_model.cpp
  sphere/model_series.cpp
  sphere/planar_models.cpp
  sphere/single_scattering.cpp
  sphere/curvature_correction.cpp
  sphere/first_order_curvature.cpp
  optics/fresnel.cpp
  renderer/photon_beam_diffusion.cpp
  renderer/normalized_diffusion.cpp
  renderer/directional_dipole.cpp
  renderer/renderer_models.cpp
)
target_include_directories(sss_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sss_core PUBLIC Boost::boost)  # header-only: the Kelvin reference
# The Reinsch step is written as a*b + c: let the compiler fuse it.
set_source_files_properties(legendre_sum.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=fast")
# The moments' recurrence sums across nodes: let the compiler vectorise that reduction.
set_source_files_properties(lighting/entering_moments.cpp PROPERTIES COMPILE_OPTIONS "-fopenmp-simd")
set_source_files_properties(sphere/model_series.cpp PROPERTIES COMPILE_OPTIONS "-fopenmp-simd")
