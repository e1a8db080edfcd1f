find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)  # header-only: Boost.Odeint
find_package(Ceres REQUIRED)  # nonlinear least squares and covariance of the global fit

# One concept per file, one folder per stage of the flow (model, measurement, fixed_points,
# identification, diagnosis, io, support): every src/**/*.cpp is part of the library.
file(GLOB_RECURSE HEM_CORE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_library(hem_core ${HEM_CORE_SOURCES})
add_library(hem::core ALIAS hem_core)
target_include_directories(hem_core PUBLIC include PRIVATE src)
target_link_libraries(hem_core PUBLIC Eigen3::Eigen Boost::headers PRIVATE Ceres::ceres hem_warnings)
target_compile_definitions(hem_core PUBLIC EIGEN_MPL2_ONLY)

# Unity batches (HEM_UNITY_BUILD): the inline code of the headers is compiled once per batch
# instead of once per file. The four heaviest sources (the ODE steppers, Ceres' solver
# templates, the FFT) stay on their own, so that they compile on the other core meanwhile, and so
# do the model terms, whose files each define the same few private names.
if(HEM_UNITY_BUILD)
  # Two batches of the rest, one for each core (the sanitizer build takes 100 s over one).
  set_target_properties(hem_core PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 16)
  file(GLOB HEM_CORE_TERM_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/effects/*.cpp")
  set_source_files_properties(src/model/time_domain.cpp src/fixed_points/local_fits.cpp
                              src/identification/model_fit.cpp src/measurement/signal.cpp
                              ${HEM_CORE_TERM_SOURCES}
                              PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endif()
