# All third-party dependencies, found once. scripts/install-deps.sh installs every one of them.
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(orocos_kdl REQUIRED)
find_package(assimp REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)

# Bullet's CMake config is broken on Debian (relative include path): use pkg-config, double precision.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
# OSMesa alone provides every GL entry point; never link libGL next to it.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)

if(ERSA_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(ERSA_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# orocos_kdl's config sets variables rather than a target on Debian; wrap it.
if(NOT TARGET ersa::kdl)
  add_library(ersa_kdl INTERFACE)
  target_include_directories(ersa_kdl SYSTEM INTERFACE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(ersa_kdl INTERFACE ${orocos_kdl_LIBRARIES})
  add_library(ersa::kdl ALIAS ersa_kdl)
endif()
