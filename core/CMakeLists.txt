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
