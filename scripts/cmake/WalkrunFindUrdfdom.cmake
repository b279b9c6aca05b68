# urdfdom (Debian liburdfdom-dev): the imported target PkgConfig::URDFDOM for walkrun::sim.
find_package(PkgConfig REQUIRED)
if(NOT TARGET PkgConfig::URDFDOM)
  pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
endif()
